// SPDX-License-Identifier: GPL-3.0-or-later
// SharedLoop: every item once, whichever threads join and whenever they do.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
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

TEST(SharedLoop, AHelperThatJoinsWhileTheOwnerIsBusyTakesTheItemsLeft) {
  // One thread of its own: the owner takes item 0 first and, inside it, waits until a helper
  // that joined has run item 1. No timing: the helper cannot find the loop closed, because the
  // owner only closes it once item 0 is done.
  std::vector<std::atomic<int>> runs(50);
  Recorder helpers;
  std::thread helper;
  std::mutex mutex;
  std::condition_variable done;
  std::thread::id ran_item_1;
  RunShared(runs.size(), 1, &helpers, [&](std::size_t i) {
    if (i == 0) {
      ASSERT_EQ(helpers.loops.size(), 1u);
      helper = std::thread([loop = helpers.loops.front()] { loop->Join(); });
      std::unique_lock<std::mutex> lock(mutex);
      done.wait(lock, [&] { return ran_item_1 != std::thread::id{}; });
    }
    if (i == 1) {
      std::lock_guard<std::mutex> lock(mutex);
      ran_item_1 = std::this_thread::get_id();
      done.notify_all();
    }
    ++runs[i];
  });
  helper.join();
  EXPECT_NE(ran_item_1, std::this_thread::get_id()) << "item 1 ran on the helper";
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i], 1) << "item " << i;
}

TEST(SharedLoop, EveryItemRunsOnceWheneverAHelperJoins) {
  // Threads of its own and a helper started from the first item: whether the helper joins in
  // time to take items is the scheduler's choice, so only what holds for every interleaving is
  // checked: each item once, and Run and the helper's Join both return.
  for (unsigned threads : {1u, 2u, 4u}) {
    std::vector<std::atomic<int>> runs(50);
    Recorder helpers;
    std::thread helper;
    std::atomic<bool> started{false};
    RunShared(runs.size(), threads, &helpers, [&](std::size_t i) {
      if (!started.exchange(true))
        helper = std::thread([loop = helpers.loops.front()] { loop->Join(); });
      ++runs[i];
    });
    helper.join();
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
