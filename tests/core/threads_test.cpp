// SPDX-License-Identifier: GPL-3.0-or-later
// core::ThreadCount: the one thread-count rule.
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>
#include <thread>

#include "trackwave/core/error.hpp"
#include "trackwave/core/threads.hpp"

namespace trackwave::core {
namespace {

// Sets TRACKWAVE_THREADS (or unsets it) for one test and restores what it was.
class ThreadsVariable {
 public:
  explicit ThreadsVariable(const char* value) {
    if (const char* old = std::getenv(kThreadsVariable)) old_ = old;
    if (value)
      setenv(kThreadsVariable, value, 1);
    else
      unsetenv(kThreadsVariable);
  }
  ~ThreadsVariable() {
    if (old_)
      setenv(kThreadsVariable, old_->c_str(), 1);
    else
      unsetenv(kThreadsVariable);
  }

 private:
  std::optional<std::string> old_;
};

TEST(ThreadCount, ARequestAboveZeroIsTakenAsItIsWhateverTheVariableSays) {
  ThreadsVariable env("3");
  EXPECT_EQ(ThreadCount(1), 1u);
  EXPECT_EQ(ThreadCount(7), 7u);
}

TEST(ThreadCount, TheDefaultIsTheMachinesHardwareThreads) {
  ThreadsVariable env(nullptr);
  const unsigned hw = std::thread::hardware_concurrency();
  EXPECT_EQ(ThreadCount(0), hw > 0 ? hw : 1u);
  EXPECT_EQ(ThreadCount(), HardwareThreads());
  EXPECT_EQ(ThreadCount(-1), HardwareThreads()) << "below 0 is the default too";
}

TEST(ThreadCount, TheVariableSetsTheDefault) {
  ThreadsVariable env("3");
  EXPECT_EQ(ThreadCount(0), 3u);
  ThreadsVariable most("1024");
  EXPECT_EQ(ThreadCount(0), 1024u);
}

TEST(ThreadCount, ABadVariableIsAnErrorNamingItAndTheValue) {
  for (const char* bad : {"0", "-2", " 2", "2x", "", "1025", "99999"}) {
    ThreadsVariable env(bad);
    try {
      ThreadCount(0);
      ADD_FAILURE() << "no error for \"" << bad << "\"";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("TRACKWAVE_THREADS=") + bad + ":"), std::string::npos) << what;
      EXPECT_NE(what.find("from 1 to 1024"), std::string::npos) << what;
    }
    EXPECT_EQ(ThreadCount(2), 2u) << "a request does not read the variable";
  }
}

}  // namespace
}  // namespace trackwave::core
