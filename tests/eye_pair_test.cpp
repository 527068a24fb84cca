// EyePair (runtime/core/eye_pair.hpp): both eyes' work done once a frame; the right eye's
// on the worker while the left eye's runs, its writes seen by the caller when run()
// returns; the caller taking the right eye back when the worker has not started it; and
// without the worker the same on the caller's thread. Under `ctest --preset tsan` (label
// threads) this is also the check that the hand-over is race-free.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <thread>
#include <vector>

#include "runtime/core/eye_pair.hpp"

namespace imp {
namespace {

using Clock = std::chrono::steady_clock;

TEST(EyePair, TheRightEyeRunsOnTheWorkerWhileTheLeftRunsAndItsWritesAreSeen) {
  EyePair pair;
  ASSERT_TRUE(pair.parallel());
  const std::thread::id caller = std::this_thread::get_id();
  std::array<std::vector<int>, 2> out;
  std::array<std::thread::id, 2> ranOn;
  std::atomic<bool> rightStarted{false};
  for (int frame = 0; frame < 200; ++frame) {
    rightStarted = false;
    auto work = [&](int eye) {
      ranOn[eye] = std::this_thread::get_id();
      if (eye == 1) rightStarted = true;
      // The left eye lasts until the right one has started (at most a second), so the
      // worker always gets there first.
      for (auto end = Clock::now() + std::chrono::seconds(1); eye == 0 && !rightStarted && Clock::now() < end;)
        std::this_thread::yield();
      out[eye].assign(1000, 0);  // reallocates on the worker: the caller must see the new buffer
      for (int i = 0; i < 1000; ++i) out[eye][i] = frame * 10 + eye + i;
    };
    pair.run(work);
    ASSERT_EQ(out[0][999], frame * 10 + 999) << frame;
    ASSERT_EQ(out[1][999], frame * 10 + 1 + 999) << frame;
    ASSERT_EQ(ranOn[0], caller);
    ASSERT_NE(ranOn[1], caller) << frame;
  }
  EXPECT_EQ(pair.rightEyesOnWorker(), 200u);
}

// A left eye too short for the worker to wake in: the caller may take the right eye
// back, and the worker's late wake-ups must then do nothing - each eye exactly once.
TEST(EyePair, EachEyeRunsOnceAFrameWhoeverTakesTheRightOne) {
  EyePair pair;
  std::array<int, 2> runs{};
  for (int frame = 1; frame <= 2000; ++frame) {
    auto work = [&](int eye) { ++runs[eye]; };
    pair.run(work);
    ASSERT_EQ(runs[0], frame);
    ASSERT_EQ(runs[1], frame);
  }
  EXPECT_LE(pair.rightEyesOnWorker(), 2000u);
}

TEST(EyePair, WithoutTheWorkerBothRunOnTheCallersThreadInOrder) {
  EyePair pair(false);
  EXPECT_FALSE(pair.parallel());
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<int> order;
  auto work = [&](int eye) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(eye);
  };
  pair.run(work);
  EXPECT_EQ(order, (std::vector<int>{0, 1}));
}

TEST(EyePair, APairDestroyedStopsItsWorkerWhetherItRanOrNot) {
  for (int i = 0; i < 20; ++i) {
    EyePair pair;
    std::array<int, 2> runs{};
    auto work = [&](int eye) { ++runs[eye]; };
    for (int k = 0; k < i % 3; ++k) pair.run(work);
    EXPECT_EQ(runs[0], i % 3);
    EXPECT_EQ(runs[1], i % 3);
  }  // each destructor joins its worker: a hang here fails the test by its timeout
}

}  // namespace
}  // namespace imp
