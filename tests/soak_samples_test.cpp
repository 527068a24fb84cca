// bench soak's figures from in-loop samples (runtime/bench/soak_samples.hpp): a leak shows
// as growth and as a slope, a flat series as neither, and the process's own footprint moves
// when it really holds more memory, descriptors or threads.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <thread>
#include <vector>

#include "runtime/bench/soak_samples.hpp"

namespace imp::bench {
namespace {

TEST(SoakSamples, ALeakOfTwoMbPer100kFramesIsItsSlopeAndItsGrowth) {
  SoakSamples s;
  for (std::uint64_t f = 2000; f <= 102000; f += 2000) s.add(f, {50.0 + 2.0 * static_cast<double>(f - 2000) / 100000, 12, 9});
  ASSERT_TRUE(s.rssSlopeMbPer100k());
  EXPECT_NEAR(*s.rssSlopeMbPer100k(), 2.0, 1e-9);
  EXPECT_NEAR(s.growth().rssMb, 2.0, 1e-9);
  EXPECT_EQ(s.growth().fds, 0);
}

TEST(SoakSamples, AFlatSeriesHasNoSlopeAndAStepHasGrowth) {
  SoakSamples flat;
  for (std::uint64_t f = 0; f < 50; ++f) flat.add(f * 1000, {80.0 + (f % 2 ? 0.01 : -0.01), 10, 8});
  EXPECT_NEAR(*flat.rssSlopeMbPer100k(), 0.0, 0.05);
  SoakSamples step;
  for (std::uint64_t f = 0; f < 50; ++f) step.add(f * 1000, {f < 25 ? 80.0 : 81.5, 10, f < 25 ? 8L : 9L});
  EXPECT_NEAR(step.growth().rssMb, 1.5, 1e-9);
  EXPECT_EQ(step.growth().threads, 1);
  EXPECT_FALSE(SoakSamples().rssSlopeMbPer100k()) << "no line through fewer than two samples";
}

TEST(SoakSamples, TheFootprintSeesMemoryDescriptorsAndThreadsHeld) {
  const Footprint before = processFootprint();
  EXPECT_GT(before.rssMb, 1.0);
  EXPECT_GE(before.fds, 3);
  EXPECT_GE(before.threads, 1);
  std::vector<char> held(16 << 20);
  std::memset(held.data(), 1, held.size());  // touched: resident
  const int fd = ::open("/dev/null", O_RDONLY);
  std::atomic<bool> stop{false};
  std::thread worker([&] {
    while (!stop) std::this_thread::yield();
  });
  const Footprint during = processFootprint();
  stop = true;
  worker.join();
  ::close(fd);
  EXPECT_GE(during.rssMb - before.rssMb, 15.0);
  EXPECT_EQ(during.fds - before.fds, 1);
  EXPECT_EQ(during.threads - before.threads, 1);
  EXPECT_EQ(held[held.size() - 1], 1);
}

}  // namespace
}  // namespace imp::bench
