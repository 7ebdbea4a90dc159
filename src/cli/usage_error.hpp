// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The CLI's own error and the --help signal: what `main` maps to exit statuses 2 and 0.
#include <stdexcept>

namespace trackwave::cli {

/// A bad command line: exit status 2. Every option is checked before any file is opened, so a
/// usage error has read and written nothing.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What --help printed; not an error (exit 0).
struct HelpShown {};

}  // namespace trackwave::cli
