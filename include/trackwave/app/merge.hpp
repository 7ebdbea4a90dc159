// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Use case: combine databases (one per line, from sharded batches) into one.
#include <optional>
#include <string>

#include "trackwave/store/database.hpp"

namespace trackwave::app {

/// Checks that `source` can be merged into the database at `into` (which may not exist yet),
/// without changing either: InputError when it is missing, ConfigError when it is `into`
/// itself, StorageError when it is not a trackwave database or of a newer schema.
void CheckMergeSource(const std::string& source, const std::string& into);

/// Merges the database at `source` into `into`: runs keep their content hashes, so a run
/// already present is skipped and merging twice adds nothing. The source is only read (opened
/// read-only): one of an older schema is upgraded in a temporary copy, which is merged.
store::MergeCounts MergeDatabase(store::Database& into, const std::string& source);

}  // namespace trackwave::app
