// The haptic loop closed on the simulated arm, in lockstep with simulated time (fast
// pace): deterministic runs; the tool pressed into the desk at the arm's force limit
// for 10 s without penetrating or oscillating more and more; the HapticFrame with the
// joint angles, T_board_base and S = handle - tool; the tool following the handle.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <vector>

#include "runtime/core/yaml_loader.hpp"
#include "runtime/haptics/haptic_loop.hpp"
#include "runtime/pipeline/haptic_setup.hpp"
#include "sim_devices/register_inputs.hpp"
#include "sim_devices/sim_context.hpp"
#include "sim_devices/sim_haptic.hpp"

namespace imp::haptics {
namespace {

// The simulated arm of a rig whose scenario's hand follows `targets` (base frame).
struct SimArm {
  pipeline::Rig rig;
  std::shared_ptr<sim::SimClock> clock;

  explicit SimArm(const std::string& targets) {
    auto config = config::parseYaml("devices: {haptic: {backend: sim}}\nscenario: {pace: fast, haptic: {hand: "
                                    "{stiffness: 200, damping: 5, targets: " + targets + "}}}",
                                    "sim_arm.yaml");
    EXPECT_TRUE(config) << config.error().message;
    DeviceRegistry registry;
    sim::registerSimInputs(registry);
    sim::provideScenario(rig.context, *config->find("scenario"));
    const DeviceRequest request{"haptic", *config->find("devices")->find("haptic"), rig.context};
    auto device = registry.create<HapticDevice>(request);
    EXPECT_TRUE(device) << device.error().message;
    rig.haptic = std::move(*device);
    clock = *sim::sharedClock(request);
  }
};

HapticsConfig configWith(const std::string& sceneYaml, const Eigen::Isometry3d& T_board_base) {
  auto root = config::parseYaml(sceneYaml, "sim_test_scene.yaml");
  EXPECT_TRUE(root) << root.error().message;
  auto scene = parseScene(*root);
  EXPECT_TRUE(scene) << scene.error().message;
  HapticsConfig c;
  c.scene = *scene;
  c.calibration.T_board_base = T_board_base;
  c.rampS = 0.2;
  return c;
}

// A ball of 35 mm radius as the tool; the desk; a cube to push around.
const char* kBallScene = R"(
tool: {mass_kg: 0.1, friction: 0.6, shapes: [{shape: sphere, radius: 0.035}]}
real: [{name: desk, shape: plane, normal: [0, 0, 1], offset: 0.0}]
objects: [{name: cube, shape: box, size: [0.03, 0.03, 0.03], position: [0.3, 0.3, 0.0151], mass_kg: 0.05}]
)";
constexpr double kRadius = 0.035;

// In the air at first, then down through the desk and held there: the arm (3.3 N) is
// too weak for the hand (200 N/m towards 5 cm below the desk) and sinks onto its stop.
const char* kPressTargets =
    "[{t: 0, position: [0, -0.17, 0.07]}, {t: 1.0, position: [0, -0.17, 0.07]}, {t: 2.0, position: [0, -0.17, -0.05]}]";

// Runs the loop for `seconds` of simulated time, one servo tick at a time, handing
// each tick's frame to `see`.
template <class See>
HapticStats runFor(SimArm& arm, HapticsConfig config, double seconds, See see) {
  auto loop = HapticLoop::create(*arm.rig.haptic, std::move(config), pipeline::hapticTime(arm.rig));
  EXPECT_TRUE(loop) << loop.error().message;
  if (!loop) return {};
  EXPECT_TRUE(arm.rig.haptic->start());
  EXPECT_TRUE((*loop)->start());
  EXPECT_TRUE((*loop)->simulatedTime());
  const int ticks = static_cast<int>(seconds * 1000);
  for (int ms = 1; ms <= ticks; ++ms) {
    arm.clock->advanceTo(ms * 1e-3);
    see(ms * 1e-3, (*loop)->latest());
  }
  (*loop)->stop();
  return (*loop)->stats();
}

TEST(HapticSim, ToolPressedIntoTheDeskAtTheForceLimitStaysPutFor10s) {
  SimArm arm(kPressTargets);
  struct Sample {
    double t, z, force;
  };
  std::vector<Sample> samples;
  samples.reserve(13000);
  const HapticStats stats = runFor(arm, configWith(kBallScene, Eigen::Isometry3d::Identity()), 12.5,
                                   [&](double t, const HapticFrame& f) {
                                     if (t >= 2.5) samples.push_back({t, f.T_board_tool.translation().z(), f.forceN.norm()});
                                   });
  ASSERT_EQ(samples.size(), 10001u);  // 2.5 s .. 12.5 s
  double deepest = 0;
  for (const Sample& s : samples) {
    deepest = std::max(deepest, kRadius - s.z);
    ASSERT_NEAR(s.force, 3.3, 1e-9) << "at t = " << s.t << ": not pressing at the force limit";
  }
  EXPECT_LE(deepest, 0.002) << "penetration " << deepest * 1e3 << " mm";
  EXPECT_LE(stats.maxPenetrationMm, 2.0);
  ASSERT_TRUE(stats.forceAudit.has_value()) << "the sim arm audits what it was told";
  EXPECT_EQ(stats.forceAudit->overRating, 0u);
  EXPECT_GT(stats.forceAudit->commands, 10000u);
  EXPECT_GT(stats.saturatedTicks, 10000u);
  // The tool's height, second by second: the swing of the last second is no larger
  // than that of the first (a growing oscillation would be).
  std::vector<double> swing;
  for (std::size_t i = 0; i + 1 < samples.size(); i += 1000) {
    double lo = 1e9, hi = -1e9;
    for (std::size_t j = i; j < i + 1000; ++j) lo = std::min(lo, samples[j].z), hi = std::max(hi, samples[j].z);
    swing.push_back(hi - lo);
  }
  ASSERT_EQ(swing.size(), 10u);
  EXPECT_LE(swing.back(), std::max(swing.front(), 1e-5) * 1.05) << "swing first " << swing.front() << " last " << swing.back();
  EXPECT_LE(*std::max_element(swing.begin(), swing.end()), 0.0005);
}

TEST(HapticSim, TheFrameCarriesJointsBasePoseAndTheSeparation) {
  SimArm arm(kPressTargets);
  Eigen::Isometry3d T_board_base(Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  T_board_base.translation() = Eigen::Vector3d(0.40, 0.06, 0.0);
  int checked = 0, pressing = 0;
  runFor(arm, configWith(kBallScene, T_board_base), 4.0, [&](double t, const HapticFrame& f) {
    if (!f.valid) return;
    ++checked;
    ASSERT_EQ(f.jointCount, 3);
    ASSERT_TRUE(f.T_board_base.isApprox(T_board_base, 1e-12));
    // The handle is where the joint angles put the stylus tip, seen from the board.
    const Eigen::Isometry3d fk = T_board_base * sim::SimHapticGeometry::forwardKinematics(f.jointAngles);
    ASSERT_NEAR((fk.translation() - f.T_board_handle.translation()).norm(), 0, 1e-9);
    ASSERT_EQ(f.separation, f.T_board_handle.translation() - f.T_board_tool.translation());
    ASSERT_EQ(f.objectCount, 1);
    if (t > 3.0) {  // on the desk: the hand sank below the tool, the arm pushes it back up
      ++pressing;
      EXPECT_LT(f.separation.z(), -0.02);
      EXPECT_GT(f.forceN.z(), 3.0);
      EXPECT_NEAR(f.T_board_tool.translation().z(), kRadius, 0.002);
    }
  });
  EXPECT_GT(checked, 3900);
  EXPECT_EQ(pressing, 1000);
}

TEST(HapticSim, TheToolFollowsTheHandleInFreeSpace) {
  // 6 cm sideways in 2 s, in the air.
  SimArm arm("[{t: 0, position: [-0.03, -0.17, 0.07]}, {t: 0.5, position: [-0.03, -0.17, 0.07]},"
             " {t: 2.5, position: [0.03, -0.17, 0.07]}]");
  double worst = 0, endGap = 1;
  runFor(arm, configWith(kBallScene, Eigen::Isometry3d::Identity()), 3.5, [&](double t, const HapticFrame& f) {
    if (t > 0.6) worst = std::max(worst, f.separation.norm());
    if (t > 3.4) endGap = f.separation.norm();
  });
  // Its weight (0.98 N at 600 N/m: 1.6 mm) and the lag of the damped spring behind 3 cm/s.
  EXPECT_LT(worst, 0.004);
  EXPECT_NEAR(endGap, 0.1 * 9.81 / 600, 0.0005);
}

TEST(HapticSim, LockstepRunsAreDeterministic) {
  auto trace = [] {
    SimArm arm(kPressTargets);
    std::vector<Eigen::Vector3d> out;
    runFor(arm, configWith(kBallScene, Eigen::Isometry3d::Identity()), 2.5,
           [&](double, const HapticFrame& f) { out.push_back(f.T_board_tool.translation() + f.forceN); });
    return out;
  };
  const auto a = trace(), b = trace();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "tick " << i;
}

}  // namespace
}  // namespace imp::haptics
