// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/core/test_hooks.hpp"

#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace trackwave::test_hooks {
namespace {

constexpr const char* kVariable = "TRACKWAVE_TEST_STOP_AT";

// The step to stop at and the how-manyth time it is reached (count 0: no hook).
struct StopAt {
  std::string step;
  long count = 0;
};

StopAt Parse(const char* value) {
  StopAt out;
  if (!value || !*value) return out;
  const std::string text(value);
  const auto colon = text.rfind(':');
  char* end = nullptr;
  const long n = colon == std::string::npos ? 0 : std::strtol(text.c_str() + colon + 1, &end, 10);
  if (colon == 0 || colon == std::string::npos || n < 1 || !end || *end != '\0') {
    std::fprintf(stderr, "trackwave: %s=%s: expected STEP:N, a step name and a count from 1 (docs/testing.md)\n",
                 kVariable, value);
    std::_Exit(2);
  }
  out.step = text.substr(0, colon);
  out.count = n;
  return out;
}

}  // namespace

void Reached(std::string_view step) {
  static const StopAt stop_at = Parse(std::getenv(kVariable));
  if (stop_at.count == 0 || step != stop_at.step) return;
  static std::atomic<long> reached{0};
  if (++reached == stop_at.count) ::raise(SIGSTOP);  // the whole process stops, every thread
}

}  // namespace trackwave::test_hooks
