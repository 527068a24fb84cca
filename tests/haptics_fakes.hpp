#pragma once
// A haptic device for the haptic loop's tests: a handle held where the test puts it,
// every force command clamped by the HAL's clamp and recorded (time, force, thread) in
// a preallocated log, so the servo tick stays allocation-free and the tests can see
// what reached the device and from which thread.
#include <array>
#include <atomic>
#include <mutex>
#include <thread>

#include "hal/haptic_device.hpp"
#include "hal/lifecycle.hpp"

namespace imp::test {

class FakeHaptic : public HapticDevice {
 public:
  struct Command {
    TimestampNs at = 0;
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    bool fromOtherThread = false;  // not the thread that reads the device (the watchdog)
  };
  static constexpr std::size_t kLog = 1 << 16;

  explicit FakeHaptic(double maxForceN = 3.3) : life_("fake-haptic") {
    limits_.maxForceN = maxForceN;
    limits_.workspaceMin = Eigen::Vector3d(-0.2, -0.2, 0.0);
    limits_.workspaceMax = Eigen::Vector3d(0.2, 0.2, 0.3);
    limits_.nominalServoHz = 1000;
    state_.jointCount = 3;
  }

  DeviceState state() const override { return life_.state(); }
  Status start() override { return life_.toRunning(); }
  Status stop() override { return life_.toStopped(); }
  std::string describe() const override { return "fake haptic"; }
  const HapticLimits& limits() const override { return limits_; }
  const KinematicChain& kinematics() const override { return chain_; }

  Result<HapticState> readState() override {
    std::lock_guard lock(mutex_);
    reader_ = std::this_thread::get_id();
    return state_;
  }
  Result<Eigen::Vector3d> commandForce(const Eigen::Vector3d& f) override {
    const Eigen::Vector3d applied = clampForce(f, limits_.maxForceN);
    std::lock_guard lock(mutex_);
    state_.appliedForce = applied;
    const std::size_t i = count_.fetch_add(1);
    if (i < kLog) log_[i] = {monotonicNowNs(), applied, std::this_thread::get_id() != reader_};
    return applied;
  }

  void setNominalServoHz(double hz) { limits_.nominalServoHz = hz; }
  void setHandle(const Eigen::Vector3d& p) {
    std::lock_guard lock(mutex_);
    state_.T_base_tip = Eigen::Isometry3d::Identity();
    state_.T_base_tip.translation() = p;
  }
  std::size_t commands() const { return std::min<std::size_t>(count_.load(), kLog); }
  Command command(std::size_t i) const {
    std::lock_guard lock(mutex_);
    return log_[i];
  }

 private:
  Lifecycle life_;
  HapticLimits limits_;
  KinematicChain chain_;
  mutable std::mutex mutex_;
  HapticState state_;
  std::thread::id reader_;
  std::array<Command, kLog> log_{};
  std::atomic<std::size_t> count_{0};
};

}  // namespace imp::test
