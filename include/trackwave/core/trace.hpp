// SPDX-License-Identifier: GPL-3.0-or-later
// Stage timing for performance work: with TRACKWAVE_TRACE=1 in the environment, Mark() writes
// "trace  12.345 ms  WHAT" to stderr, the time since the program was loaded. Off (one branch
// on a cached flag) otherwise. Thread-safe; for a few dozen marks per run, not inner loops.
// Each mark is also a step a test can stop the process at (test_hooks.hpp).
#pragma once
#include <string_view>

namespace trackwave::trace {

bool Enabled();
void Mark(std::string_view what);

}  // namespace trackwave::trace
