// The force audit (issue 29): the simulated arm counts every force it is told against its
// motors' rating, on each path a force takes - the servo tick, the watchdog's zero, the
// stop - whatever clamp made it. A clamp to the device's own limit keeps the count at 0;
// a clamp that lets more through (the rig's max_force_n above the motors' rated_force_n)
// is counted, where a check of the clamp's output against the same limit saw nothing.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "runtime/core/yaml_loader.hpp"
#include "runtime/haptics/servo_loop.hpp"
#include "runtime/haptics/watchdog.hpp"
#include "sim_devices/register_inputs.hpp"
#include "sim_devices/sim_context.hpp"
#include "sim_devices/sim_haptic.hpp"

namespace imp::haptics {
namespace {

constexpr TimestampNs kMs = 1'000'000;

// The sim device from a rig node and a scenario, as the registry makes it.
struct AuditRig {
  ParamNode config;
  RigContext context;
  DeviceRegistry registry;
  std::unique_ptr<HapticDevice> device;

  explicit AuditRig(const std::string& yaml) {
    auto parsed = config::parseYaml(yaml, "force_audit_test.yaml");
    EXPECT_TRUE(parsed) << parsed.error().message;
    if (!parsed) return;
    config = std::move(*parsed);
    sim::registerSimInputs(registry);
    sim::provideScenario(context, *config.find("scenario"));
    auto made = registry.create<HapticDevice>(request());
    EXPECT_TRUE(made) << made.error().message;
    if (!made) return;
    device = std::move(*made);
    EXPECT_TRUE(device->start());
  }
  DeviceRequest request() { return DeviceRequest{"haptic", *config.find("devices")->find("haptic"), context}; }
  void advanceTo(double simS) { (*sim::sharedClock(request()))->advanceTo(simS); }
  ForceAudit audit() const {
    auto a = device->forceAudit();
    EXPECT_TRUE(a.has_value());
    return a ? *a : ForceAudit{};
  }
};

const char* kRated = "devices: {haptic: {backend: sim}}\nscenario: {haptic: {}}";
// The driver clamps to 8 N; the motors are rated 3.3 N: the clamp does not protect them.
const char* kBrokenClamp = "devices: {haptic: {backend: sim, max_force_n: 8}}\nscenario: {haptic: {rated_force_n: 3.3}}";

TEST(ForceAudit, AClampToTheRatingIsNoViolation) {
  AuditRig rig(kRated);
  ASSERT_NE(rig.device, nullptr);
  auto applied = rig.device->commandForce(Eigen::Vector3d(0, 0, -8));
  ASSERT_TRUE(applied);
  EXPECT_NEAR(applied->norm(), 3.3, 1e-12);
  const ForceAudit a = rig.audit();
  EXPECT_DOUBLE_EQ(a.ratingN, 3.3);
  EXPECT_EQ(a.commands, 1u);
  EXPECT_EQ(a.overRating, 0u);
  EXPECT_NEAR(a.maxN, 3.3, 1e-12);
}

TEST(ForceAudit, AForceBeyondTheRatingIsCountedAndSoIsEveryMillisecondItActs) {
  AuditRig rig(kBrokenClamp);
  ASSERT_NE(rig.device, nullptr);
  auto applied = rig.device->commandForce(Eigen::Vector3d(0, 0, -6));
  ASSERT_TRUE(applied);
  EXPECT_NEAR(applied->norm(), 6, 1e-12) << "the device's own clamp (8 N) lets it through";
  rig.advanceTo(0.005);
  ASSERT_TRUE(rig.device->readState());
  const ForceAudit a = rig.audit();
  EXPECT_EQ(a.overRating, 1u);
  EXPECT_GE(a.stepsOverRating, 4u);
  EXPECT_NEAR(a.maxN, 6, 1e-12);
}

// Servo ticks with the tool far below the handle: the coupling asks for more than any
// limit (until, with 8 N, the arm has nearly reached the workspace's floor). Then the servo stalls (the watchdog zeroes the force) and the device stops.
struct ServoOnTheSimArm {
  LoopChannels channels;
  std::unique_ptr<ServoLoop> servo;
  std::unique_ptr<Watchdog> dog;

  explicit ServoOnTheSimArm(HapticDevice& device) {
    ServoSettings s;
    s.rampS = 0;  // the full force from the first tick
    s.historySamples = 16;
    servo = std::make_unique<ServoLoop>(device, s, channels);
    dog = std::make_unique<Watchdog>(device, channels, StallRule{kMs, kMs / 2}, StallRule{kMs, 3 * kMs / 4});
  }
  void toolAt(TimestampNs t, const Eigen::Vector3d& p) {
    ToolSample& tool = channels.tools.back();
    tool.valid = true;
    tool.timestamp = t;
    tool.tool.pose = Eigen::Isometry3d::Identity();
    tool.tool.pose.translation() = p;
    channels.tools.publish();
  }
};

void tickPullingHard(AuditRig& rig, ServoOnTheSimArm& loop, int ticks) {
  for (int i = 1; i <= ticks; ++i) {
    rig.advanceTo(0.001 * i);
    const TimestampNs now = i * kMs;
    loop.toolAt(now, Eigen::Vector3d(0, -0.17, -0.5));  // 0.5 m under the handle: ~300 N asked
    loop.channels.physicsBeat.begin(now);
    loop.channels.physicsBeat.end();
    loop.servo->tick(now);
  }
}

TEST(ForceAudit, EveryPathATakesIsToldToTheArm) {
  for (const char* yaml : {kRated, kBrokenClamp}) {
    AuditRig rig(yaml);
    ASSERT_NE(rig.device, nullptr);
    ServoOnTheSimArm loop(*rig.device);
    tickPullingHard(rig, loop, 20);
    EXPECT_GE(loop.servo->counters().saturatedTicks.load(), 15u) << yaml;
    EXPECT_EQ(rig.audit().commands, 20u) << yaml;
    // The servo's tick at 21 ms never ends: the watchdog zeroes the force itself.
    loop.channels.servoBeat.begin(21 * kMs);
    loop.dog->check(21 * kMs + kMs / 2 + 1);
    ASSERT_TRUE(loop.channels.safety.stalled.load()) << yaml;
    EXPECT_EQ(rig.audit().commands, 21u) << "the watchdog's zero reached the arm; " << yaml;
    ASSERT_TRUE(rig.device->stop());
    const ForceAudit a = rig.audit();
    EXPECT_EQ(a.commands, 22u) << "the stop's zero reached the arm; " << yaml;
    if (yaml == kRated) {
      EXPECT_EQ(a.overRating, 0u) << "clamped to the rating: nothing beyond it";
      EXPECT_EQ(a.stepsOverRating, 0u);
    } else {
      // Each tick that asked for more than 3.3 N got up to 8 N through: all beyond the motors.
      EXPECT_GE(a.overRating, 15u);
      EXPECT_GE(a.stepsOverRating, a.overRating - 1);
      EXPECT_NEAR(a.maxN, 8, 1e-9);
    }
  }
}

}  // namespace
}  // namespace imp::haptics
