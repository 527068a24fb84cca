// The virtual coupling against hand-computed cases, the workspace clamp, the tool's
// orientation torque, the force ramp, and the clamp property over random commands -
// the HAL's clamp, the simulated arm's, and the servo tick's (the clamp is the only
// path a force takes to the device).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "haptics_fakes.hpp"
#include "runtime/haptics/coupling.hpp"
#include "runtime/haptics/force_ramp.hpp"
#include "runtime/haptics/servo_loop.hpp"

namespace imp::haptics {
namespace {

const CouplingGains kGains{600, 4, 15, 0.7};

TEST(Coupling, SpringPullsTheHandleTowardsTheTool) {
  // 600 N/m over 10 mm: 6 N along +x, no velocities.
  const Eigen::Vector3d f = couplingForce(kGains, {0, 0, 0}, {0, 0, 0}, {0.01, 0, 0}, {0, 0, 0});
  EXPECT_NEAR((f - Eigen::Vector3d(6, 0, 0)).norm(), 0, 1e-12);
}

TEST(Coupling, DamperOpposesTheRelativeVelocity) {
  // Handle 20 mm above the tool, moving down at 0.1 m/s: -12 N from the spring, +0.4 N
  // from the damper (4 N s/m * 0.1 m/s): -11.6 N.
  const Eigen::Vector3d f = couplingForce(kGains, {0, 0, 0.02}, {0, 0, -0.1}, {0, 0, 0}, {0, 0, 0});
  EXPECT_NEAR((f - Eigen::Vector3d(0, 0, -11.6)).norm(), 0, 1e-12);
}

TEST(Coupling, ThreeDimensionalCase) {
  // k (x_t - x_h) = 600 * (0.005, 0.002, -0.003) = (3, 1.2, -1.8);
  // b (v_t - v_h) = 4 * (-0.02, 0.01, 0.01) = (-0.08, 0.04, 0.04).
  const Eigen::Vector3d f =
      couplingForce(kGains, {0.1, -0.2, 0.05}, {0.02, 0, -0.01}, {0.105, -0.198, 0.047}, {0, 0.01, 0});
  EXPECT_NEAR((f - Eigen::Vector3d(2.92, 1.24, -1.76)).norm(), 0, 1e-12);
}

TEST(Coupling, EqualPositionsAndVelocitiesGiveNoForce) {
  EXPECT_EQ(couplingForce(kGains, {0.1, 0.2, 0.3}, {1, 2, 3}, {0.1, 0.2, 0.3}, {1, 2, 3}).norm(), 0);
}

TEST(Coupling, TargetIsClampedIntoTheWorkspace) {
  HapticLimits limits;
  limits.workspaceMin = Eigen::Vector3d(-1, -1, 0);
  limits.workspaceMax = Eigen::Vector3d(1, 1, 1);
  EXPECT_EQ(clampToWorkspace({2, 0.5, -0.3}, limits), Eigen::Vector3d(1, 0.5, 0));
  EXPECT_EQ(clampToWorkspace({0.5, -0.5, 0.5}, limits), Eigen::Vector3d(0.5, -0.5, 0.5));
  // A device that states no workspace: nothing is clamped.
  EXPECT_EQ(clampToWorkspace({7, 8, 9}, HapticLimits{}), Eigen::Vector3d(7, 8, 9));
}

TEST(Coupling, OrientationTorqueIsASecondOrderSystemPerAxis) {
  const Eigen::Matrix3d inertia = Eigen::Vector3d(2e-4, 3e-4, 1e-5).asDiagonal();
  const Eigen::Matrix3d Rh = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double wn = 2 * std::numbers::pi * 15;
  // At rest, 0.1 rad off about z: I_zz * wn^2 * 0.1.
  Eigen::Vector3d t = orientationTorque(kGains, Rh, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), inertia);
  EXPECT_NEAR(t.z(), 1e-5 * wn * wn * 0.1, 1e-12);
  EXPECT_NEAR(t.head<2>().norm(), 0, 1e-15);
  // Turning at 1 rad/s about z as well: minus I_zz * 2 * 0.7 * wn * 1.
  t = orientationTorque(kGains, Rh, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1), inertia);
  EXPECT_NEAR(t.z(), 1e-5 * (wn * wn * 0.1 - 2 * 0.7 * wn), 1e-12);
}

TEST(ForceRamp, RisesLinearlyFromZeroAndRestarts) {
  ForceRamp ramp(0.5);
  const TimestampNs t0 = 1'000'000'000;
  EXPECT_EQ(ramp.scale(t0), 0.0);
  EXPECT_NEAR(ramp.scale(t0 + 250'000'000), 0.5, 1e-12);
  EXPECT_NEAR(ramp.scale(t0 + 400'000'000), 0.8, 1e-12);
  EXPECT_EQ(ramp.scale(t0 + 500'000'000), 1.0);
  EXPECT_EQ(ramp.scale(t0 + 9'000'000'000), 1.0);
  ramp.restart();
  EXPECT_EQ(ramp.scale(t0 + 10'000'000'000), 0.0);
  EXPECT_NEAR(ramp.scale(t0 + 10'100'000'000), 0.2, 1e-12);
}

Eigen::Vector3d randomForce(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1, 1), magnitude(0, 100);
  const Eigen::Vector3d dir(unit(rng), unit(rng), unit(rng));
  return dir.normalized() * magnitude(rng);
}

TEST(ForceClamp, NeverExceedsTheLimitAndKeepsTheDirection) {
  std::mt19937 rng(13);
  for (int i = 0; i < 100000; ++i) {
    const Eigen::Vector3d f = randomForce(rng);
    const Eigen::Vector3d c = clampForce(f, 3.3);
    ASSERT_LE(c.norm(), 3.3 * (1 + 1e-12)) << f.transpose();
    if (f.norm() <= 3.3) {
      ASSERT_EQ(c, f);
    } else {
      ASSERT_NEAR(c.normalized().dot(f.normalized()), 1.0, 1e-12);
      ASSERT_NEAR(c.norm(), 3.3, 1e-9);
    }
  }
}

TEST(ForceClamp, NonFiniteCommandsBecomeZero) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(clampForce(Eigen::Vector3d(nan, 0, 0), 3.3), Eigen::Vector3d::Zero());
  EXPECT_EQ(clampForce(Eigen::Vector3d(inf, 1, 0), 3.3), Eigen::Vector3d::Zero());  // not NaN
  EXPECT_EQ(clampForce(Eigen::Vector3d(0, -inf, 0), 3.3), Eigen::Vector3d::Zero());
}

// The servo tick with tools anywhere (far outside the workspace too): what reaches the
// device never exceeds its limit, and asking for more is counted as saturation.
TEST(ServoTick, EveryCommandIsClampedWhateverTheTool) {
  auto device = std::make_unique<test::FakeHaptic>(3.3);
  ASSERT_TRUE(device->start());
  LoopChannels channels;
  channels.resetSlots();
  ServoSettings settings;
  settings.rampS = 0;  // full force at once
  ServoLoop servo(*device, settings, channels);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> where(-2, 2), speed(-5, 5);
  const TimestampNs t0 = 1'000'000'000;
  for (int i = 0; i < 20000; ++i) {
    const TimestampNs now = t0 + static_cast<TimestampNs>(i) * servo.periodNs();
    ToolSample& tool = channels.tools.back();
    tool.valid = true;
    tool.timestamp = now;
    tool.tool.pose.translation() = Eigen::Vector3d(where(rng), where(rng), where(rng));
    tool.tool.velocity = Eigen::Vector3d(speed(rng), speed(rng), speed(rng));
    channels.tools.publish();
    device->setHandle(Eigen::Vector3d(where(rng), where(rng), where(rng)) * 0.1);
    servo.tick(now);
  }
  EXPECT_GT(servo.counters().saturatedTicks.load(), 10000u);  // the tools were mostly far away
  ASSERT_EQ(device->commands(), 20000u);
  double largest = 0;
  for (std::size_t i = 0; i < device->commands(); ++i) largest = std::max(largest, device->command(i).force.norm());
  EXPECT_LE(largest, 3.3 * (1 + 1e-12));
  EXPECT_GT(largest, 3.2);  // the limit was reached, not avoided
}

// A tool 5 mm beside the handle, at rest: the tick commands exactly the coupling force
// (turned into the base frame) once the ramp is done.
TEST(ServoTick, CommandsTheCouplingForceInTheBaseFrame) {
  auto device = std::make_unique<test::FakeHaptic>(3.3);
  ASSERT_TRUE(device->start());
  LoopChannels channels;
  channels.resetSlots();
  ServoSettings settings;
  settings.rampS = 0;
  settings.gains = kGains;
  settings.T_board_base = Eigen::Isometry3d(Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  settings.T_board_base.translation() = Eigen::Vector3d(0.4, 0.06, 0);
  ServoLoop servo(*device, settings, channels);
  device->setHandle({0, -0.17, 0.06});  // base frame
  const Eigen::Vector3d handleBoard = settings.T_board_base * Eigen::Vector3d(0, -0.17, 0.06);
  ToolSample& tool = channels.tools.back();
  tool.valid = true;
  tool.timestamp = 1'000'000;
  tool.tool.pose.translation() = handleBoard + Eigen::Vector3d(0.005, 0, 0);  // 5 mm along board x
  channels.tools.publish();
  servo.tick(1'000'000);
  // Board x is the base's +y (Rz(-90) maps base y onto board x): 3 N along base +y.
  const Eigen::Vector3d f = device->command(device->commands() - 1).force;
  EXPECT_NEAR((f - Eigen::Vector3d(0, 3, 0)).norm(), 0, 1e-9) << f.transpose();
  channels.frames.refresh();
  const HapticFrame& frame = channels.frames.front();
  EXPECT_TRUE(frame.valid);
  EXPECT_NEAR((frame.separation - Eigen::Vector3d(-0.005, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((frame.forceN - Eigen::Vector3d(3, 0, 0)).norm(), 0, 1e-9);  // board frame
}

}  // namespace
}  // namespace imp::haptics
