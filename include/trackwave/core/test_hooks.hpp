// SPDX-License-Identifier: GPL-3.0-or-later
// A hook for tests that must act at a chosen step of a run rather than at a wall-clock moment:
// with TRACKWAVE_TEST_STOP_AT=STEP:N in the environment, the process stops itself (SIGSTOP)
// the N-th time one of its threads reaches STEP, a step named by trace::Mark (which calls
// Reached). The test, waiting for the stop (waitpid with WUNTRACED), then kills it (SIGKILL: a
// crash at that step) or inspects its outputs and lets it go on (SIGCONT). Inert when unset
// (one branch on a cached value); a malformed value ends the process with status 2 at the
// first step, naming the variable, its value and the form expected. docs/testing.md lists the steps.
#pragma once
#include <string_view>

namespace trackwave::test_hooks {

/// Called by trace::Mark at each named step.
void Reached(std::string_view step);

}  // namespace trackwave::test_hooks
