#pragma once
// A simulated Phantom Omni-like haptic device: three joints (base yaw, shoulder
// pitch, elbow pitch) and a fixed stylus. Its tip is a point mass stepped at a fixed
// 1 ms, pushed by the clamped force command and by a model of the user's hand
// (a spring-damper towards a scripted target), so force rendering can be tested
// closed-loop and deterministically in fast mode. The arm itself (sim_arm.hpp) is the
// rig's shared resource: the sim camera draws the same arm at each frame's time.
//
// Base frame: origin on the table under the yaw axis, x to the user's right,
// y away from the user, z up; at zero angles the arm reaches towards the user (-y).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "hal/haptic_device.hpp"
#include "hal/registry.hpp"
#include "sim_devices/sim_clock.hpp"
#include "sim_devices/sim_switch.hpp"  // DisconnectWindow

namespace imp::sim {

struct SimHapticGeometry {
  static constexpr double kShoulderHeight = 0.13;  // joint 1 above the base origin
  static constexpr double kUpperArm = 0.133;
  static constexpr double kForearm = 0.133;
  static constexpr double kLinkRadius = 0.012;
  static constexpr double kStylusLength = 0.06;  // gimbal to pen tip, angled 60 deg down
  static constexpr double kStylusDownRad = 1.0471975511965976;
  static constexpr double kStopMargin = 0.02;  // mechanical stops beyond the workspace box
  // Nominal workspace centre (base frame); every point of the box plus the stop margin
  // is reachable with the elbow up and inside the joint limits.
  static Eigen::Vector3d nominalCentre() { return {0.0, -0.17, 0.06}; }
  static constexpr std::array<double, 3> kJointMin{-1.0, -0.4, -2.3};
  static constexpr std::array<double, 3> kJointMax{1.0, 1.6, 0.3};

  static KinematicChain chain();
  // Joint angles that put the stylus tip at `tip` (base frame), clamped to the limits.
  static std::array<double, kMaxHapticJoints> inverseKinematics(const Eigen::Vector3d& tip);
  // T_base_tip for the joint angles (the end of the stylus link).
  static Eigen::Isometry3d forwardKinematics(const std::array<double, kMaxHapticJoints>& q);
};

struct SimHapticConfig {
  HapticLimits limits;
  double massKg = 0.05;
  double dampingNsPerM = 0.5;  // the device's own friction
  DisconnectWindow disconnect;
  struct Target {
    double t = 0;  // sim seconds
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
  };
  double handStiffness = 200;  // N/m
  double handDamping = 5;      // N s/m
  std::vector<Target> handTargets;  // piecewise linear; empty = hold the nominal centre
  struct Press {
    double at = 0;
    double hold = 0;
    int button = 0;  // the stylus button's bit
  };
  std::vector<Press> buttonPresses;
  // Where the arm truly stands on the desk (T_board_base; the scenario's `true_base`):
  // ground truth for scoring a haptic calibration, and the frame of hand targets given
  // with `hand.frame: board`. Nothing but tests and benches may read it.
  std::optional<Eigen::Isometry3d> trueBase;
  bool handInBoardFrame = false;
  // Gaussian noise on each reported tip coordinate (sigma, metres): a hand that does not
  // hold the tip exactly still, an encoder's quantisation. Seeded the same every run.
  double tipNoiseM = 0;
  // The motors' physical rating (the scenario's `rated_force_n`; 0: the device's
  // max_force_n): what the arm holds every force that acts on it against (ForceAudit).
  // A rig whose max_force_n is above it has a clamp that does not protect the motors.
  double ratedForceN = 0;
};

// params: the device's rig node; scenario: the scenario's `haptic` section (its `base`,
// where the arm stands on the desk, is the camera's: see scene.hpp).
Result<SimHapticConfig> parseSimHapticConfig(const ParamNode& params, const ParamNode& scenario);

// What the simulated arm tells the composition root through the rig's context (under
// kSimHapticKey), so that nothing casts a device to find out: where it truly stands
// (ground truth: scoring only). In fast pace it also offers the simulated clock as the
// haptic reads' stepped clock (hal/stepped_clock.hpp): reading it moves that time.
inline constexpr const char* kSimHapticKey = "sim.haptic";
struct SimHapticFacts {
  std::optional<Eigen::Isometry3d> trueBase;
};

class SimArm;

class SimHaptic : public HapticDevice {
 public:
  static constexpr TimestampNs kStepNs = 1'000'000;

  SimHaptic(std::string name, std::shared_ptr<SimArm> arm, std::shared_ptr<SimClock> clock);

  DeviceState state() const override;
  Status start() override;
  Status stop() override;
  std::string describe() const override;

  const HapticLimits& limits() const override { return config_.limits; }
  const KinematicChain& kinematics() const override { return chain_; }
  Result<HapticState> readState() override;
  Result<Eigen::Vector3d> commandForce(const Eigen::Vector3d& forceN) override;
  std::optional<ForceAudit> forceAudit() const override;

  // Where the simulated hand pulls the tip at sim time t (base frame).
  Eigen::Vector3d handTarget(double t) const;
  // Ground truth (see SimHapticConfig::trueBase): scoring only.
  const std::optional<Eigen::Isometry3d>& trueBasePose() const { return config_.trueBase; }

 private:
  Status requireConnected(const char* operation, TimestampNs nowNs) const;

  mutable std::mutex mutex_;
  Lifecycle lifecycle_;
  std::shared_ptr<SimArm> arm_;
  SimHapticConfig config_;  // the arm's, fixed once the device is made
  std::shared_ptr<SimClock> clock_;
  KinematicChain chain_;
  std::mt19937 rng_{7};
  std::normal_distribution<double> noise_{0.0, 1.0};
};

Result<std::unique_ptr<HapticDevice>> makeSimHaptic(const DeviceRequest& request);

}  // namespace imp::sim
