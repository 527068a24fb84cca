#pragma once
// The simulated Omni-like arm itself: its tip, a point mass stepped at a fixed 1 ms,
// pushed by the clamped force command and by the model of the user's hand. One per
// rig, shared through RigContext (sharedArm) by the sim haptic device, which commands
// and reads it, and by the sim camera, which draws it at each frame's time - so the
// device and the pictures agree on where the arm is at every sim time.
//
// Time only moves forward by advance(); the last second of steps is kept, so a frame
// whose time the servo loop has already stepped past is drawn where the arm was then.
#include <Eigen/Core>
#include <array>
#include <memory>
#include <mutex>
#include <vector>

#include "hal/registry.hpp"
#include "sim_devices/sim_haptic.hpp"

namespace imp::sim {

class SimArm {
 public:
  static constexpr TimestampNs kStepNs = 1'000'000;
  static constexpr std::size_t kHistorySteps = 1000;

  explicit SimArm(SimHapticConfig config);

  // The haptic device's own config (its rig node and the scenario) replaces the
  // scenario-only one the camera made when it asked first. Only before the first step:
  // an arm that has moved under one config cannot be given another.
  Status adopt(SimHapticConfig config);
  const SimHapticConfig& config() const { return config_; }

  struct Snapshot {
    TimestampNs simNs = 0;  // time of the last step
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // tip, base frame
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Vector3d commanded = Eigen::Vector3d::Zero();  // clamped
  };
  // Steps up to nowNs (sim ns) and returns the state then.
  Snapshot advance(TimestampNs nowNs);
  // Steps up to nowNs, then sets the force that acts from now on - as it is given: the
  // arm records every force it is told and counts those beyond its rating (forceAudit).
  void command(TimestampNs nowNs, const Eigen::Vector3d& force);
  void clearCommand();
  // What acted on the arm so far, against its rating (SimHapticConfig::ratedForceN).
  ForceAudit forceAudit();
  // Joint angles at sim time tNs: stepped forward when tNs is ahead of the arm, from
  // the kept steps when behind (the oldest kept one beyond that).
  std::array<double, kMaxHapticJoints> jointsAt(TimestampNs tNs);

  Eigen::Vector3d handTarget(double t) const;
  std::uint32_t buttonsAt(double t) const;

 private:
  void stepTo(TimestampNs nowNs);
  void step(TimestampNs t);
  Eigen::Vector3d handTargetVelocity(double t) const;

  std::mutex mutex_;
  SimHapticConfig config_;
  bool stepped_ = false;
  TimestampNs simNs_ = 0;
  Eigen::Vector3d position_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d commanded_ = Eigen::Vector3d::Zero();
  ForceAudit audit_;
  std::vector<Eigen::Vector3d> history_;  // tip at step k kept at k % kHistorySteps
};

// The rig's one arm. The first asker makes it: the haptic device from its config, or
// the camera from the scenario's `haptic` section with the device's default params.
Result<std::shared_ptr<SimArm>> sharedArm(const DeviceRequest& request, const SimHapticConfig& config);
Result<std::shared_ptr<SimArm>> sharedArm(const DeviceRequest& request);

}  // namespace imp::sim
