// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The per-item error policy of the commands that handle several files, runs or databases
// (ingest, analyze, batch, merge): one rule, here (docs/architecture.md, docs/commands.md).
#include <exception>

namespace trackwave::app {

/// True when `e`, raised while one item (a file, a run, a source database) was handled, is that
/// item's problem: bad data (InputError), a configuration the item calls for (ConfigError: its
/// profile, a table row its speed needs) or a computation that failed on it (NumericalError).
/// The item is then skipped and reported, the others are done, and the command's exit status is
/// 1 at the end. Anything else (a database problem, StorageError; a bug) concerns every item and
/// stops the command. The command's own configuration (its options and the files they name) is
/// checked before the first item is touched, and a problem there stops the command before it
/// has changed anything.
bool IsItemError(const std::exception& e);

}  // namespace trackwave::app
