// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/core/trace.hpp"

#include "trackwave/core/test_hooks.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <atomic>
#include <ctime>

namespace trackwave::trace {
namespace {

// Initialised when the program is loaded, before main: the origin of the marks.
const auto kLoaded = std::chrono::steady_clock::now();
const bool kEnabled = [] {
  const char* v = std::getenv("TRACKWAVE_TRACE");
  return v && *v && std::strcmp(v, "0") != 0;
}();

}  // namespace

bool Enabled() { return kEnabled; }

void Mark(std::string_view what) {
  test_hooks::Reached(what);
  if (!kEnabled) return;
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - kLoaded).count();
  // Threads are numbered in the order they first mark (0: usually main), so that the marks of
  // the steps that run at once can be told apart.
  static std::atomic<int> threads{0};
  thread_local const int thread = threads++;
  // The thread's own CPU time beside the wall time: a step that takes longer than its CPU time
  // waited (for a core, a lock or the disk).
  timespec cpu{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu);
  const double cpu_ms = static_cast<double>(cpu.tv_sec) * 1e3 + static_cast<double>(cpu.tv_nsec) * 1e-6;
  // One fprintf per mark: stdio locks the stream, so lines from threads do not interleave.
  std::fprintf(stderr, "trace %9.3f ms  [%d] %.*s  (thread cpu %.3f ms)\n", ms, thread, static_cast<int>(what.size()),
               what.data(), cpu_ms);
}

}  // namespace trackwave::trace
