// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/core/threads.hpp"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <thread>

#include "trackwave/core/error.hpp"

namespace trackwave::core {

unsigned HardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

unsigned ThreadCount(int requested) {
  if (requested > 0) return static_cast<unsigned>(requested);
  const char* env = std::getenv(kThreadsVariable);
  if (!env) return HardwareThreads();
  // Digits only (no sign, no space, no suffix): strtoul alone would take "-1" and " 2".
  const std::string text = env;
  bool digits = !text.empty() && text.size() <= 4;
  for (char c : text) digits = digits && c >= '0' && c <= '9';
  const unsigned long v = digits ? std::stoul(text) : 0;
  if (v < 1 || v > kMaxThreads)
    throw ConfigError(std::string(kThreadsVariable) + "=" + text + ": expected a whole number of threads from 1 to " +
                      std::to_string(kMaxThreads) + "; unset it for the machine's " +
                      std::to_string(HardwareThreads()) + " hardware threads");
  return static_cast<unsigned>(v);
}

}  // namespace trackwave::core
