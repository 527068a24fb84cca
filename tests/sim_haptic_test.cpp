// The simulated Omni-like device: force clamping, kinematics consistent with the
// HAL's linkPoses, the hand model pulling the tip, faults, lifecycle, config errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "runtime/core/yaml_loader.hpp"
#include "sim_devices/register_inputs.hpp"
#include "sim_devices/sim_context.hpp"
#include "sim_devices/sim_haptic.hpp"

namespace imp::sim {
namespace {

struct HapticRig {
  ParamNode config;
  RigContext context;
  DeviceRegistry registry;

  explicit HapticRig(const std::string& yaml) {
    auto parsed = config::parseYaml(yaml, "haptic_test.yaml");
    EXPECT_TRUE(parsed.has_value()) << parsed.error().message;
    if (parsed) config = std::move(*parsed);
    registerSimInputs(registry);
  }
  DeviceRequest request() {
    if (const ParamNode* scenario = config.find("scenario")) provideScenario(context, *scenario);
    return DeviceRequest{"haptic", *config.find("devices")->find("haptic"), context};
  }
  Result<std::unique_ptr<HapticDevice>> create() {
    return registry.create<HapticDevice>(request());
  }
  std::shared_ptr<SimClock> clock() { return *sharedClock(request()); }
};

std::unique_ptr<HapticDevice> startedHaptic(HapticRig& rig) {
  auto dev = rig.create();
  EXPECT_TRUE(dev.has_value()) << dev.error().message;
  if (!dev) return nullptr;
  EXPECT_TRUE((*dev)->start().has_value());
  return std::move(*dev);
}

HapticState stateAt(HapticRig& rig, HapticDevice& dev, double simS) {
  rig.clock()->advanceTo(simS);
  auto state = dev.readState();
  EXPECT_TRUE(state.has_value()) << state.error().message;
  return state ? *state : HapticState{};
}

const char* kPlain = "devices: {haptic: {backend: sim}}";

TEST(SimHaptic, LimitsAndChainDescribeAnOmniLikeArm) {
  HapticRig rig(kPlain);
  auto dev = rig.create();
  ASSERT_TRUE(dev.has_value());
  const HapticLimits& limits = (*dev)->limits();
  EXPECT_DOUBLE_EQ(limits.maxForceN, 3.3);
  EXPECT_DOUBLE_EQ(limits.nominalServoHz, 1000);
  const Eigen::Vector3d centre = SimHapticGeometry::nominalCentre();
  EXPECT_TRUE(limits.workspaceMin.isApprox(centre - Eigen::Vector3d(0.08, 0.06, 0.035)));
  EXPECT_TRUE(limits.workspaceMax.isApprox(centre + Eigen::Vector3d(0.08, 0.06, 0.035)));
  const auto& links = (*dev)->kinematics().links;
  ASSERT_EQ(links.size(), 4u);  // base yaw, shoulder, elbow, stylus
  EXPECT_DOUBLE_EQ(links[1].end.norm(), 0.133);
  EXPECT_DOUBLE_EQ(links[2].end.norm(), 0.133);
  EXPECT_DOUBLE_EQ(links[1].radius, 0.012);
  EXPECT_NE((*dev)->describe().find("3.3 N"), std::string::npos) << (*dev)->describe();
}

TEST(SimHaptic, ForceIsClampedToTheLimitKeepingItsDirection) {
  HapticRig rig(kPlain);
  auto dev = startedHaptic(rig);
  ASSERT_NE(dev, nullptr);
  auto big = dev->commandForce(Eigen::Vector3d(3, 4, 0));
  ASSERT_TRUE(big.has_value());
  EXPECT_NEAR(big->norm(), 3.3, 1e-12);
  EXPECT_TRUE(big->normalized().isApprox(Eigen::Vector3d(0.6, 0.8, 0)));
  EXPECT_TRUE(stateAt(rig, *dev, 0.01).appliedForce.isApprox(*big));

  auto small = dev->commandForce(Eigen::Vector3d(0.5, -1, 0.25));
  ASSERT_TRUE(small.has_value());
  EXPECT_TRUE(small->isApprox(Eigen::Vector3d(0.5, -1, 0.25)));

  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto bad = dev->commandForce(Eigen::Vector3d(nan, 0, 0));
  ASSERT_TRUE(bad.has_value());
  EXPECT_TRUE(bad->isZero());
}

TEST(SimHaptic, ReportedTipMatchesForwardKinematicsOfTheChain) {
  HapticRig rig(kPlain);
  auto dev = startedHaptic(rig);
  ASSERT_NE(dev, nullptr);
  const HapticState state = stateAt(rig, *dev, 0.5);
  EXPECT_EQ(state.jointCount, 3);
  const KinematicChain& chain = dev->kinematics();
  Eigen::Isometry3d fk = linkPoses(chain, state.jointAngles).back();
  fk.translate(chain.links.back().end);
  EXPECT_TRUE(fk.translation().isApprox(state.T_base_tip.translation(), 1e-12));
  EXPECT_TRUE(fk.linear().isApprox(state.T_base_tip.linear(), 1e-12));
  // With no scenario the hand holds the nominal centre, and IK puts the tip there.
  EXPECT_LT((state.T_base_tip.translation() - SimHapticGeometry::nominalCentre()).norm(), 1e-9);
}

TEST(SimHaptic, InverseKinematicsCoversTheWholeWorkspaceWithinJointLimits) {
  HapticRig rig(kPlain);
  auto dev = rig.create();
  ASSERT_TRUE(dev.has_value());
  const HapticLimits& limits = (*dev)->limits();
  const double margin = SimHapticGeometry::kStopMargin;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j)
      for (int k = 0; k <= 4; ++k) {
        const Eigen::Vector3d a(i / 4.0, j / 4.0, k / 4.0);
        const Eigen::Vector3d lo = limits.workspaceMin.array() - margin;
        const Eigen::Vector3d hi = limits.workspaceMax.array() + margin;
        const Eigen::Vector3d p = lo + a.cwiseProduct(hi - lo);
        const auto q = SimHapticGeometry::inverseKinematics(p);
        for (int n = 0; n < 3; ++n) {
          EXPECT_GT(q[n], SimHapticGeometry::kJointMin[n]) << p.transpose();
          EXPECT_LT(q[n], SimHapticGeometry::kJointMax[n]) << p.transpose();
        }
        const Eigen::Vector3d back = SimHapticGeometry::forwardKinematics(q).translation();
        EXPECT_LT((back - p).norm(), 1e-9) << p.transpose();
      }
}

TEST(SimHaptic, HandSpringPullsTheTipTowardsTheScriptedTarget) {
  HapticRig rig(R"(
devices: {haptic: {backend: sim}}
scenario:
  haptic:
    hand:
      stiffness: 200
      damping: 5
      targets: [{t: 0, position: [0, -0.17, 0.06]}, {t: 0.5, position: [0.04, -0.17, 0.06]}]
)");
  auto dev = startedHaptic(rig);
  ASSERT_NE(dev, nullptr);
  const Eigen::Vector3d goal(0.04, -0.17, 0.06);
  const HapticState start = stateAt(rig, *dev, 0.0);
  EXPECT_NEAR(start.T_base_tip.translation().x(), 0.0, 1e-9);
  const HapticState moving = stateAt(rig, *dev, 0.25);
  EXPECT_GT(moving.T_base_tip.translation().x(), 0.005);
  EXPECT_LT(moving.T_base_tip.translation().x(), 0.02);  // lags the target (0.02 m at 0.25 s)
  EXPECT_GT(moving.tipVelocity.x(), 0.0);
  const HapticState settled = stateAt(rig, *dev, 1.5);
  EXPECT_LT((settled.T_base_tip.translation() - goal).norm(), 1e-3);
  EXPECT_LT(settled.tipVelocity.norm(), 1e-2);
  EXPECT_NE(settled.jointAngles[0], start.jointAngles[0]);  // the base yawed to follow
}

TEST(SimHaptic, ConstantForceStretchesTheHandSpringByForceOverStiffness) {
  HapticRig rig(R"(
devices: {haptic: {backend: sim}}
scenario: {haptic: {hand: {stiffness: 200, damping: 5}}}
)");
  auto dev = startedHaptic(rig);
  ASSERT_NE(dev, nullptr);
  ASSERT_TRUE(dev->commandForce(Eigen::Vector3d(0, 0, 2)).has_value());
  const HapticState state = stateAt(rig, *dev, 1.0);
  const Eigen::Vector3d offset =
      state.T_base_tip.translation() - SimHapticGeometry::nominalCentre();
  EXPECT_NEAR(offset.z(), 2.0 / 200, 5e-4);
  EXPECT_NEAR(offset.x(), 0.0, 1e-9);
}

TEST(SimHaptic, StepsAreFixedMillisecondsOfSimTime) {
  HapticRig rig(kPlain);
  auto dev = startedHaptic(rig);
  ASSERT_NE(dev, nullptr);
  EXPECT_EQ(stateAt(rig, *dev, 0.0105).timestamp, rig.clock()->toMonotonic(0.0) + 10'000'000);
  EXPECT_EQ(stateAt(rig, *dev, 0.0125).timestamp, rig.clock()->toMonotonic(0.0) + 12'000'000);
}

TEST(SimHaptic, ScriptedButtonSetsBitZero) {
  HapticRig rig(R"(
devices: {haptic: {backend: sim}}
scenario: {haptic: {buttons: [{at: 1.0, hold: 0.5}]}}
)");
  auto dev = startedHaptic(rig);
  ASSERT_NE(dev, nullptr);
  EXPECT_EQ(stateAt(rig, *dev, 0.9).buttons, 0u);
  EXPECT_EQ(stateAt(rig, *dev, 1.2).buttons, 1u);
  EXPECT_EQ(stateAt(rig, *dev, 2.0).buttons, 0u);
}

TEST(SimHaptic, DisconnectFailsBothCallsDropsTheCommandAndRecovers) {
  HapticRig rig(R"(
devices: {haptic: {backend: sim, faults: {disconnect_at: 1.0, reconnect_at: 2.0}}}
)");
  auto dev = startedHaptic(rig);
  ASSERT_NE(dev, nullptr);
  ASSERT_TRUE(dev->commandForce(Eigen::Vector3d(1, 0, 0)).has_value());
  rig.clock()->advanceTo(1.5);
  auto state = dev->readState();
  ASSERT_FALSE(state.has_value());
  EXPECT_EQ(state.error().code, ErrorCode::Disconnected);
  auto force = dev->commandForce(Eigen::Vector3d(1, 0, 0));
  ASSERT_FALSE(force.has_value());
  EXPECT_EQ(force.error().code, ErrorCode::Disconnected);

  const HapticState back = stateAt(rig, *dev, 3.0);
  EXPECT_TRUE(back.appliedForce.isZero());  // the command did not survive the unplug
  EXPECT_LT((back.T_base_tip.translation() - SimHapticGeometry::nominalCentre()).norm(), 1e-4);
  EXPECT_TRUE(dev->commandForce(Eigen::Vector3d(1, 0, 0)).has_value());
}

TEST(SimHaptic, OutOfStateCallsNameTheState) {
  HapticRig rig(kPlain);
  auto dev = rig.create();
  ASSERT_TRUE(dev.has_value());
  auto early = (*dev)->readState();
  ASSERT_FALSE(early.has_value());
  EXPECT_EQ(early.error().code, ErrorCode::InvalidState);
  EXPECT_NE(early.error().message.find("configured"), std::string::npos);
  ASSERT_TRUE((*dev)->start().has_value());
  ASSERT_TRUE((*dev)->stop().has_value());
  auto late = (*dev)->commandForce(Eigen::Vector3d(1, 0, 0));
  ASSERT_FALSE(late.has_value());
  EXPECT_NE(late.error().message.find("stopped"), std::string::npos);
  EXPECT_NE(late.error().message.find("commandForce"), std::string::npos);
}

TEST(SimHaptic, BadConfigNamesTheKey) {
  auto errorOf = [](const std::string& yaml) {
    HapticRig rig(yaml);
    auto dev = rig.create();
    EXPECT_FALSE(dev.has_value());
    return dev ? std::string() : dev.error().message;
  };
  auto force = errorOf("devices: {haptic: {backend: sim, max_force_n: -1}}");
  EXPECT_NE(force.find("max_force_n"), std::string::npos) << force;
  auto box = errorOf(
      "devices: {haptic: {backend: sim, workspace: {min: [0, 0, 0], max: [0.1, -0.1, 0.1]}}}");
  EXPECT_NE(box.find("workspace.max"), std::string::npos) << box;
  auto position = errorOf(
      "devices: {haptic: {backend: sim}}\n"
      "scenario: {haptic: {hand: {targets: [{t: 0, position: [0, 0]}]}}}");
  EXPECT_NE(position.find("targets[0].position"), std::string::npos) << position;
  auto stiff = errorOf(
      "devices: {haptic: {backend: sim}}\nscenario: {haptic: {hand: {stiffness: 1e6}}}");
  EXPECT_NE(stiff.find("stiffness"), std::string::npos) << stiff;
  auto typo = errorOf("devices: {haptic: {backend: sim, max_force: 3}}");
  EXPECT_NE(typo.find("unknown key 'max_force'"), std::string::npos) << typo;
}

}  // namespace
}  // namespace imp::sim
