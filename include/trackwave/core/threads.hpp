// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The one rule for how many threads a computation runs on (docs/architecture.md, "Threads").

namespace trackwave::core {

/// The variable that sets the thread count of every computation left at its default.
inline constexpr const char* kThreadsVariable = "TRACKWAVE_THREADS";
/// The most threads TRACKWAVE_THREADS may ask for.
inline constexpr unsigned kMaxThreads = 1024;

/// The threads a computation runs on: `requested` when it is above 0; otherwise (0, "default")
/// the TRACKWAVE_THREADS environment variable when it is set, a whole number 1 to kMaxThreads;
/// otherwise the machine's hardware threads (at least 1). Throws ConfigError naming the variable
/// and its value when it is set to anything else. No result depends on it: only how fast.
unsigned ThreadCount(int requested = 0);

/// ThreadCount(0) without the variable: the machine's hardware threads, at least 1.
unsigned HardwareThreads();

}  // namespace trackwave::core
