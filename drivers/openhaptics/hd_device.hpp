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
//   max_force_n: 3.3       every command is clamped to this (the HAL's clampForce)
//   servo_hz: 1000
//   stale_ms: 50           state older than this (the scheduler stopped) reads as Disconnected
//   workspace: {min: [x,y,z], max: [x,y,z]}  metres, HD frame (x right, y up, z to the user)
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
};

struct HdSnapshot {
  TimestampNs timestamp = 0;
  double position[3]{}, velocity[3]{}, transform[16]{}, joints[3]{}, gimbal[3]{};
  int buttons = 0;
  HDErrorInfo error{HD_SUCCESS, 0, 0};  // the first error the scheduler saw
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

 private:
  static HDCallbackCode servoCallback(void* self);
  HDCallbackCode servo();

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
  HDErrorInfo firstError_{HD_SUCCESS, 0, 0};  // scheduler thread only
  Eigen::Vector3d applied_ = Eigen::Vector3d::Zero();
};

void registerOpenHaptics(DeviceRegistry& registry);

}  // namespace imp::drivers::openhaptics
