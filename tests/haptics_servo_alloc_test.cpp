// Nothing in a servo tick allocates: every operator new in this binary is counted on
// the thread that asked for it while the tick runs, and a thousand ticks - reading the
// device, the coupling, the clamp, both slots published - count none.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <vector>

#include "haptics_fakes.hpp"
#include "runtime/haptics/servo_loop.hpp"

namespace {
thread_local bool tCounting = false;
thread_local std::size_t tAllocations = 0;
}  // namespace

void* operator new(std::size_t n) {
  if (tCounting) ++tAllocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace imp::haptics {
namespace {

TEST(ServoTick, AllocatesNothing) {
  auto device = std::make_unique<test::FakeHaptic>(3.3);
  ASSERT_TRUE(device->start());
  auto channels = std::make_unique<LoopChannels>();
  channels->resetSlots();
  ServoSettings settings;
  settings.rampS = 0.2;
  std::uint64_t seamCalls = 0;
  ServoLoop servo(*device, settings, *channels, [&](std::uint64_t) { ++seamCalls; });
  device->setHandle({0.01, 0.02, 0.1});
  const TimestampNs t0 = 5'000'000'000;
  servo.tick(t0);  // outside the count: whatever a first call may set up
  tAllocations = 0;
  for (int i = 1; i <= 1000; ++i) {
    const TimestampNs now = t0 + i * servo.periodNs();
    ToolSample& tool = channels->tools.back();  // the physics' side, outside the count
    tool.valid = true;
    tool.timestamp = now - 500'000;
    tool.tool.pose.translation() = Eigen::Vector3d(0.0, 0.02, 0.09 + 1e-5 * i);
    tool.objectCount = 3;
    channels->tools.publish();
    tCounting = true;
    servo.tick(now);
    tCounting = false;
  }
  EXPECT_EQ(tAllocations, 0u);
  EXPECT_EQ(seamCalls, 1001u);
  EXPECT_EQ(servo.counters().ticks.load(), 1001u);
  // The ticks did their work: forces ramped up and reached the device.
  EXPECT_GT(device->command(device->commands() - 1).force.norm(), 1.0);
}

TEST(ServoTick, TheCounterSeesAnAllocation) {  // the test above would notice one
  tAllocations = 0;
  tCounting = true;
  std::vector<double> v(64, 1.0);  // what a careless tick might do
  tCounting = false;
  volatile double keep = v.back();
  (void)keep;
  EXPECT_EQ(tAllocations, 1u);
}

}  // namespace
}  // namespace imp::haptics
