#pragma once
// Backend "openhaptics": a Touch / Phantom Omni through the HD API. The HD
// scheduler owns the device's servo thread (1 kHz); our callback copies the
// device state out and the latest force command in, through lock-free
// latest-value slots, so neither the scheduler nor imp's servo loop waits.
//
// Rig keys (devices.haptic):
//   backend: openhaptics
//   library: libHD.so      what to dlopen (default libHD.so on the loader path)
//   device: ""             HD device name from Touch Setup; empty: HD_DEFAULT_DEVICE
//   max_force_n: <device>  every command is clamped to this (the HAL's clampForce);
//                          default and ceiling: the device's HD_NOMINAL_MAX_FORCE
//                          (a Touch says 3.3 N; its HD_NOMINAL_MAX_CONTINUOUS_FORCE,
//                          0.88 N, is what it holds without warming its motors)
//   servo_hz: 1000
//   stale_ms: 50           state older than this (the scheduler stopped) reads as Disconnected
//   workspace: {min: [x,y,z], max: [x,y,z]}  metres, HD frame (x right, y up, z to the user)
//
// HD errors (hd_api.hpp, classifyHdError): a force error (max force or velocity
// exceeded, warm motors) zeroes the force of one frame and servoing goes on; a
// communication, timer or scheduler error (or a device fault) ends the callback and
// readState() says Disconnected. The calibration is checked in the callback
// (hdCheckCalibration); one that needs an update is updated with the device's style
// (hdUpdateCalibration); one that needs manual input (the stylus in the inkwell)
// holds the force at zero until it is done.
#include <atomic>
#include <memory>

#include "drivers/openhaptics/hd_api.hpp"
#include "hal/haptic_device.hpp"
#include "hal/lifecycle.hpp"
#include "hal/registry.hpp"
#include "runtime/core/triple_buffer.hpp"

namespace imp::drivers::openhaptics {

struct HdConfig {
  std::string library = "libHD.so";
  std::string device;
  HapticLimits limits;
  TimestampNs staleNs = 50'000'000;
  // What the device says of itself (read at open).
  double nominalMaxForceN = 0, nominalContinuousForceN = 0;
  int calibrationStyle = 0;  // the HD_CALIBRATION_* style hdUpdateCalibration gets (0: none supported)
};

struct HdSnapshot {
  TimestampNs timestamp = 0;
  double position[3]{}, velocity[3]{}, transform[16]{}, joints[3]{}, gimbal[3]{};
  int buttons = 0;
  HDErrorInfo error{HD_SUCCESS, 0, 0};  // the error that ended servoing, if one did
  HDenum calibration = 0;               // hdCheckCalibration's last answer (0: not asked yet)
  long forceErrors = 0, otherErrors = 0;  // recovered from, since start
  HDerror lastForceError = HD_SUCCESS, lastOtherError = HD_SUCCESS;
};

class HdDevice final : public HapticDevice {
 public:
  HdDevice(std::string name, HdApi api, HHD handle, HdConfig config);
  ~HdDevice() override;

  DeviceState state() const override { return life_.state(); }
  Status start() override;
  Status stop() override;
  std::string describe() const override;
  const HapticLimits& limits() const override { return config_.limits; }
  // No link geometry for the Omni yet: the renderer hides nothing.
  const KinematicChain& kinematics() const override { return chain_; }
  Result<HapticState> readState() override;
  Result<Eigen::Vector3d> commandForce(const Eigen::Vector3d& forceN) override;

  // As of the last readState().
  HDenum calibration() const { return seen_.calibration; }
  long forceErrors() const { return seen_.forceErrors; }

 private:
  static HDCallbackCode servoCallback(void* self);
  HDCallbackCode servo();
  void drainErrors();
  void checkCalibration();

  Lifecycle life_;
  HdApi api_;
  HHD handle_;
  HdConfig config_;
  KinematicChain chain_;
  HDSchedulerHandle callback_ = 0;
  bool scheduled_ = false;
  TripleBuffer<HdSnapshot> state_;            // scheduler -> servo loop
  TripleBuffer<Eigen::Vector3d> force_;       // servo loop -> scheduler
  std::atomic<bool> forceOn_{false};
  // Scheduler thread only.
  HDErrorInfo fatal_{HD_SUCCESS, 0, 0};
  long forceErrors_ = 0, otherErrors_ = 0;
  HDerror lastForceError_ = HD_SUCCESS, lastOtherError_ = HD_SUCCESS;
  bool zeroNextFrame_ = false;
  HDenum calibration_ = 0;
  long ticks_ = 0;
  // imp's servo loop (readState/commandForce).
  HdSnapshot seen_;
  Eigen::Vector3d applied_ = Eigen::Vector3d::Zero();
};

void registerOpenHaptics(DeviceRegistry& registry);

}  // namespace imp::drivers::openhaptics
