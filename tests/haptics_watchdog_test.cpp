// The watchdog: its stall rule on made-up heartbeats and clocks (exact, no waiting),
// and on real time a servo tick stalled through the seam: the force goes to zero while
// the tick is stuck, from the watchdog's thread, and ramps up from zero afterwards.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "haptics_fakes.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/haptics/haptic_loop.hpp"
#include "runtime/haptics/watchdog.hpp"

namespace imp::haptics {
namespace {

constexpr TimestampNs kMs = 1'000'000;

TEST(StallRule, ARunningTickStallsAfterTheThreshold) {
  const StallRule rule{1 * kMs, kMs / 2};
  const BeatView running{true, true, 10 * kMs};
  EXPECT_EQ(stallDeadline(running, rule), 10 * kMs + kMs / 2);
  EXPECT_FALSE(stalledAt(running, 10 * kMs + kMs / 2, rule));
  EXPECT_TRUE(stalledAt(running, 10 * kMs + kMs / 2 + 1, rule));
}

TEST(StallRule, ALateTickStallsThresholdAfterItWasDue) {
  const StallRule rule{1 * kMs, kMs / 2};
  const BeatView idle{true, false, 10 * kMs};  // ended; the next one is due at 11 ms
  EXPECT_FALSE(stalledAt(idle, 11 * kMs + kMs / 2, rule));
  EXPECT_TRUE(stalledAt(idle, 11 * kMs + kMs / 2 + 1, rule));
  EXPECT_FALSE(stalledAt(BeatView{}, 100 * kMs, rule));  // a loop that never ticked is not stalled
}

TEST(Watchdog, ZeroesTheForceOnAStalledServoTickAndClearsAfter) {
  auto device = std::make_unique<test::FakeHaptic>();
  ASSERT_TRUE(device->start());
  LoopChannels channels;
  Watchdog dog(*device, channels, {1 * kMs, kMs / 2}, {1 * kMs, 3 * kMs / 4});
  channels.physicsBeat.begin(0);
  channels.physicsBeat.end();
  channels.servoBeat.begin(0);  // a servo tick begins at 0 ms and does not end
  EXPECT_EQ(dog.check(kMs / 4), kMs / 2 + 1);  // looks again just as it would be stalled
  EXPECT_FALSE(channels.safety.stalled.load());
  EXPECT_EQ(device->commands(), 0u);
  dog.check(kMs / 2 + 1);
  EXPECT_TRUE(channels.safety.stalled.load());
  EXPECT_EQ(channels.safety.servoStalls.load(), 1u);
  ASSERT_EQ(device->commands(), 1u);
  EXPECT_TRUE(device->command(0).force.isZero());
  ASSERT_EQ(dog.recordCount(), 1);
  EXPECT_TRUE(dog.record(0).servo);
  EXPECT_EQ(dog.record(0).onset, 0);
  dog.check(kMs);  // still stalled: no second trip, no second command
  EXPECT_EQ(channels.safety.trips.load(), 1u);
  EXPECT_EQ(device->commands(), 1u);
  channels.servoBeat.end();  // the tick finally ends; the physics ticks on
  channels.servoBeat.begin(2 * kMs);
  channels.servoBeat.end();
  channels.physicsBeat.begin(2 * kMs);
  channels.physicsBeat.end();
  dog.check(2 * kMs + 1000);
  EXPECT_FALSE(channels.safety.stalled.load());
  EXPECT_EQ(channels.safety.trips.load(), 1u);  // the servo sees the trip and ramps up again
}

TEST(Watchdog, APhysicsStepThatNeverComesIsAStall) {
  auto device = std::make_unique<test::FakeHaptic>();
  ASSERT_TRUE(device->start());
  LoopChannels channels;
  Watchdog dog(*device, channels, {1 * kMs, kMs / 2}, {1 * kMs, 3 * kMs / 4});
  channels.physicsBeat.begin(0);
  channels.physicsBeat.end();  // the next step is due at 1 ms; at 1.75 ms it is a stall
  dog.check(1 * kMs + 3 * kMs / 4);
  EXPECT_FALSE(channels.safety.stalled.load());
  dog.check(1 * kMs + 3 * kMs / 4 + 1);
  EXPECT_TRUE(channels.safety.stalled.load());
  EXPECT_EQ(channels.safety.physicsStalls.load(), 1u);
  ASSERT_EQ(dog.recordCount(), 1);
  EXPECT_FALSE(dog.record(0).servo);
  EXPECT_EQ(dog.record(0).onset, 1 * kMs);  // when the missed step was due
}

// The tool hangs from the handle by the coupling (its weight, about 1 N, is what the
// user feels); at tick 300 the servo stalls for 60 ms inside its tick.
HapticsConfig hangingTool() {
  auto scene = config::parseYaml(R"(
gravity: [0, 0, -9.81]
tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.01}]}
real: [{name: desk, shape: plane, normal: [0, 0, 1], offset: 0}]
)", "watchdog_test_scene.yaml");
  EXPECT_TRUE(scene) << scene.error().message;
  HapticsConfig c;
  auto parsed = parseScene(*scene);
  EXPECT_TRUE(parsed) << parsed.error().message;
  c.scene = *parsed;
  c.rampS = 0.1;
  c.realtime.enabled = false;  // a shared test machine: best effort
  // Thresholds far above what a loaded machine's scheduling delays reach, far below the
  // injected 60 ms: the test is about what happens on a stall, the bench about how fast.
  c.watchdog = {5.0, 10.0};
  return c;
}

// Issue 30: haptics.servo_hz 0 takes the device's rate, and a device saying 1e9 Hz made the
// loop size its history for it (bad_alloc): the rate resolved is checked as a configured one.
TEST(HapticLoopRate, ADevicesRateOutOfRangeIsRefusedNotAllocated) {
  for (double hz : {1e9, 1e7, 100.0}) {
    auto device = std::make_unique<test::FakeHaptic>();
    device->setNominalServoHz(hz);
    HapticsConfig config = hangingTool();
    config.servoHz = 0;
    auto loop = HapticLoop::create(*device, std::move(config), std::make_shared<MonotonicTime>());
    ASSERT_FALSE(loop) << hz;
    EXPECT_NE(loop.error().message.find("must be within [500, 10000] Hz"), std::string::npos) << loop.error().message;
  }
}

TEST(Watchdog, AStalledServoTickHasItsForceZeroedAndThenRampsUp) {
  auto device = std::make_unique<test::FakeHaptic>();
  device->setHandle({0, 0, 0.15});
  ASSERT_TRUE(device->start());
  std::atomic<TimestampNs> stallBegin{0}, stallEnd{0};
  LoopSeams seams;
  seams.servoAfterRead = [&](std::uint64_t tick) {
    if (tick != 300) return;
    stallBegin = monotonicNowNs();
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    stallEnd = monotonicNowNs();
  };
  auto loop = HapticLoop::create(*device, hangingTool(), std::make_shared<MonotonicTime>(), seams);
  ASSERT_TRUE(loop) << loop.error().message;
  ASSERT_TRUE((*loop)->start());
  while (stallEnd.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  (*loop)->stop();
  const HapticStats stats = (*loop)->stats();
  EXPECT_GE(stats.servoStalls, 1u);
  // The watchdog's zero command, from its own thread, while the tick was stuck.
  bool zeroedDuringStall = false;
  std::size_t firstAfter = 0;
  for (std::size_t i = 0; i < device->commands(); ++i) {
    const auto c = device->command(i);
    if (c.at > stallBegin && c.at < stallEnd && c.fromOtherThread && c.force.isZero()) zeroedDuringStall = true;
    if (firstAfter == 0 && c.at > stallEnd && !c.fromOtherThread) firstAfter = i;
  }
  EXPECT_TRUE(zeroedDuringStall);
  // Before the stall the tool's weight was felt in full; after it the force starts
  // from zero and grows back over the ramp.
  ASSERT_GT(firstAfter, 0u);
  const double steady = device->command(firstAfter - 2).force.norm();
  EXPECT_GT(steady, 0.5);
  EXPECT_LT(device->command(firstAfter).force.norm(), 0.2 * steady);
  std::size_t later = firstAfter;
  while (later < device->commands() && device->command(later).at < stallEnd + 50 * kMs) ++later;
  ASSERT_LT(later, device->commands());
  EXPECT_GT(device->command(later).force.norm(), device->command(firstAfter + 1).force.norm());
}

}  // namespace
}  // namespace imp::haptics

namespace imp::haptics {
namespace {

// Issue 29: `bench haptics` on a loaded machine reported 8 mm of penetration into the desk
// in one run and 0.2 mm in the next. Found on the way: when the servo stalled, the watchdog
// zeroed the force within a millisecond, but the servo's next tick counted the force it had
// last commanded as held all through the stall, and the physics gave the tool that impulse
// in one step - a 200 ms stall at 3.3 N is 0.66 N s, 6.6 m/s on the 0.1 kg tool. Here, made-up
// clocks: the tool pressed onto the desk at the force limit, the servo silent for 200 ms, the
// watchdog tripping 1.9 ms after its last tick; the impulse ends where the force did. (The
// sphere on the plane takes even the old kick without sinking in; the thin wrench against the
// box's edge, where the bench saw it, is not reproduced here.)
TEST(Watchdog, AStalledServoGivesTheToolNoImpulseTheHandNeverGot) {
  auto device = std::make_unique<test::FakeHaptic>(3.3);
  ASSERT_TRUE(device->start());
  const HapticsConfig config = hangingTool();
  LoopChannels channels;
  channels.resetSlots();
  ServoSettings s;
  s.rampS = 0;
  s.historySamples = 16;
  s.toolStaleNs = 2 * kMs;
  ServoLoop servo(*device, s, channels);
  auto world = PhysicsWorld::create(config.scene);
  ASSERT_TRUE(world) << world.error().message;
  PhysicsLoop physics(std::move(*world), 1000, s.gains, channels, 16);
  Watchdog dog(*device, channels, {kMs, kMs / 2}, {kMs, 3 * kMs / 4});
  device->setHandle({0, 0, 0.01});  // the sphere (r 10 mm) resting on the desk
  auto millisecond = [&](int i, bool servoTicks) {
    if (servoTicks) servo.tick(i * kMs);
    physics.step(i * kMs + kMs / 2);
    dog.check(i * kMs + 9 * kMs / 10);
  };
  int t = 1;
  for (; t <= 300; ++t) millisecond(t, true);
  device->setHandle({0, 0, -0.03});  // the hand pushes through the desk: 3.3 N on the tool
  for (; t <= 600; ++t) millisecond(t, true);
  const double pressed = physics.counters().maxPenetrationM.load();
  EXPECT_LT(pressed, 0.002) << "pressed at the limit, before the stall";
  channels.handles.refresh();
  const Eigen::Vector3d before = channels.handles.front().impulse;
  for (; t <= 800; ++t) millisecond(t, false);  // the servo stalls for 200 ms
  ASSERT_EQ(channels.safety.servoStalls.load(), 1u);
  millisecond(t++, true);
  channels.handles.refresh();
  const Eigen::Vector3d kick = channels.handles.front().impulse - before;
  // The force was held from the last tick (600 ms) to the watchdog's zero (601.9 ms).
  EXPECT_NEAR(kick.norm(), 3.3 * 1.9e-3, 1e-6) << "not 3.3 N x 200 ms = 0.66 N s";
  for (int end = t + 500; t <= end; ++t) millisecond(t, true);
  EXPECT_LT(physics.counters().maxPenetrationM.load(), 0.002)
      << "the tool went " << physics.counters().maxPenetrationM.load() * 1e3 << " mm into the desk";
}

}  // namespace
}  // namespace imp::haptics
