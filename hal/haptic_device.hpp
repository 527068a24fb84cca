#pragma once
// A grounded haptic device with a stylus (Phantom Omni-like). The limits struct is
// what every force command is clamped to (CHAI3D's cHapticDeviceInfo); the
// kinematic chain with approximate link geometry lets the renderer project the
// device into screen space and hide it (dissertation §6.5.1).
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "hal/device.hpp"

namespace imp {

struct HapticLimits {
  double maxForceN = 0;
  Eigen::Vector3d workspaceMin = Eigen::Vector3d::Zero();  // device base frame, metres
  Eigen::Vector3d workspaceMax = Eigen::Vector3d::Zero();
  double nominalServoHz = 1000;
};

// Joint i sits at the end of link i-1 plus `offset` (link i-1's frame; the base frame
// for joint 0) and turns about `axis`; link i is drawn as a capsule of `radius` from
// its joint to `end` (in link i's frame), where joint i+1 sits.
struct HapticLink {
  std::string name;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  double radius = 0;
};

struct KinematicChain {
  std::vector<HapticLink> links;
};

constexpr int kMaxHapticJoints = 6;

struct HapticState {
  TimestampNs timestamp = 0;
  int jointCount = 0;
  std::array<double, kMaxHapticJoints> jointAngles{};  // radians
  Eigen::Isometry3d T_base_tip = Eigen::Isometry3d::Identity();
  Eigen::Vector3d tipVelocity = Eigen::Vector3d::Zero();  // m/s, base frame
  Eigen::Vector3d appliedForce = Eigen::Vector3d::Zero();  // N, after clamping
  std::uint32_t buttons = 0;                               // bit i = stylus button i
};

// What the device was actually told, counted where a force leaves for its motors - on
// every path (servo tick, watchdog zero, stop), independent of the clamp that made it -
// against the motors' physical rating. Ground truth for scoring: the simulated arm
// records every force that acts on it; a backend that cannot see its own output reports
// none (HapticDevice::forceAudit's nullopt).
struct ForceAudit {
  double ratingN = 0;               // the motors' rating the forces are held against
  std::uint64_t commands = 0;       // every force the device was told
  std::uint64_t overRating = 0;     // of those, the ones beyond ratingN
  std::uint64_t stepsOverRating = 0;  // device steps (1 ms on the sim) during which one acted
  double maxN = 0;                  // the largest force told
};

// The pose of every link frame for the given joint angles (base frame).
std::vector<Eigen::Isometry3d> linkPoses(const KinematicChain& chain,
                                         const std::array<double, kMaxHapticJoints>& joints);

class HapticDevice : public Device {
 public:
  virtual const HapticLimits& limits() const = 0;
  virtual const KinematicChain& kinematics() const = 0;
  virtual Result<HapticState> readState() = 0;
  // Clamps to limits().maxForceN (keeping the direction); returns the force applied.
  virtual Result<Eigen::Vector3d> commandForce(const Eigen::Vector3d& forceN) = 0;
  // Scoring only (see ForceAudit): no stage reads it to decide a force.
  virtual std::optional<ForceAudit> forceAudit() const { return std::nullopt; }
};

// The clamp every backend applies.
inline Eigen::Vector3d clampForce(const Eigen::Vector3d& f, double maxForceN) {
  // Not finite: zero (an infinite component would otherwise scale to NaN below).
  if (!f.allFinite()) return Eigen::Vector3d::Zero();
  const double n = f.norm();
  if (!(n > maxForceN)) return f;
  return f * (maxForceN / n);
}

}  // namespace imp
