// SPDX-License-Identifier: GPL-3.0-or-later
// SharedLoop: every item once, whichever threads join and whenever they do.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "trackwave/core/shared_loop.hpp"

namespace trackwave::core {
namespace {

// Keeps the offered loops; the test decides when (and whether) a thread joins them.
class Recorder : public LoopHelpers {
 public:
  void Offer(std::shared_ptr<SharedLoop> loop) override { loops.push_back(std::move(loop)); }
  std::vector<std::shared_ptr<SharedLoop>> loops;
};

TEST(SharedLoop, EveryItemRunsOnceOnItsOwnThreadsAndOnHelpersThatJoin) {
  for (unsigned threads : {1u, 2u, 4u}) {
    std::vector<std::atomic<int>> runs(50);
    std::atomic<bool> helper_ran{false};
    Recorder helpers;
    std::thread helper;
    RunShared(runs.size(), threads, &helpers, [&](std::size_t i) {
      // The first item starts a helper that joins while the loop is under way.
      if (i == 0) {
        EXPECT_EQ(helpers.loops.size(), 1u);
        helper = std::thread([loop = helpers.loops.front(), &helper_ran] {
          helper_ran = true;
          loop->Join();
        });
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      ++runs[i];
    });
    helper.join();
    EXPECT_TRUE(helper_ran);
    for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i], 1) << "item " << i << ", " << threads << " threads";
  }
}

TEST(SharedLoop, AJoinAfterTheLastItemIsTakenReturnsAtOnce) {
  Recorder helpers;
  int ran = 0;
  RunShared(3, 1, &helpers, [&](std::size_t) { ++ran; });
  ASSERT_EQ(helpers.loops.size(), 1u);
  EXPECT_FALSE(helpers.loops[0]->Open());
  helpers.loops[0]->Join();  // the body's captures are gone: it must not run
  EXPECT_EQ(ran, 3);
}

TEST(SharedLoop, AThrowingItemStopsTheRestAndIsRethrownByTheOwner) {
  // On the owner's thread alone the order is fixed: items 0-2 run, 3 throws, none after it begins.
  int ran_alone = 0;
  EXPECT_THROW(RunShared(100, 1, nullptr,
                         [&](std::size_t i) {
                           if (i == 3) throw std::runtime_error("item 3");
                           ++ran_alone;
                         }),
               std::runtime_error);
  EXPECT_EQ(ran_alone, 3);

  // With two threads the other one may finish every remaining item before the throw lands
  // (the scheduler decides), so only what holds for every interleaving is checked: the error
  // reaches the owner and no item runs twice.
  std::vector<std::atomic<int>> runs(100);
  EXPECT_THROW(RunShared(runs.size(), 2, nullptr,
                         [&](std::size_t i) {
                           if (i == 3) throw std::runtime_error("item 3");
                           ++runs[i];
                         }),
               std::runtime_error);
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_LE(runs[i], 1) << "item " << i;
}

TEST(SharedLoop, OneItemIsNotOffered) {
  Recorder helpers;
  int ran = 0;
  RunShared(1, 2, &helpers, [&](std::size_t) { ++ran; });
  EXPECT_EQ(ran, 1);
  EXPECT_TRUE(helpers.loops.empty());
}

}  // namespace
}  // namespace trackwave::core
