#pragma once
// Backend "falcon": a Novint Falcon (libusb, through the FalconUsb seam) as a
// HapticDevice. Each readState() is one packet exchange - the firmware answers every
// command packet with one reply - so the servo loop's rate is the USB rate; a force
// from commandForce() goes out with the next exchange.
//
// Rig keys (devices.haptic):
//   backend: falcon
//   index: 0               which Falcon on the bus (0403:cb48), default 0
//   firmware: <path>       Novint's firmware file, uploaded when the device has none
//                          (after a power cycle), up to 10 tries with the device
//                          opened again between them. Never shipped with imp.
//   max_force_n: 8.0       every command is clamped to this (the HAL's clampForce)
//   servo_hz: 1000
//   counts_per_nm: 10000   motor counts per N m of arm torque: libnifalcon's value
//                          (FalconKinematicStamper::getForces), UNMEASURED here:
//                          `imp calibrate haptic --force-gain-kg M` measures it (a
//                          known weight on the grip). A command past +-4095 on any
//                          motor scales all three down together, so the force keeps
//                          its direction.
//   workspace: {min: [x,y,z], max: [x,y,z]}  metres, falcon frame (falcon_kinematics.hpp)
//   reconnect_ms: 1000     after an unplug or a power cut, how often readState() looks for
//                          the Falcon again (0: at every read). Back, it is connected as
//                          at start (the firmware uploaded again if it lost it) and must
//                          home again before any force goes out.
// The Falcon's encoders are relative: until each motor has found its index mark
// (move the grip through its range; the LED is red meanwhile, green after) the
// position is meaningless, so no force is sent before then.
#include <spdlog/spdlog.h>

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "drivers/falcon/falcon_firmware.hpp"
#include "drivers/falcon/falcon_kinematics.hpp"
#include "drivers/falcon/falcon_packet.hpp"
#include "drivers/falcon/falcon_usb.hpp"
#include "hal/haptic_device.hpp"
#include "hal/lifecycle.hpp"
#include "hal/registry.hpp"

namespace imp::drivers::falcon {

struct FalconConfig {
  int index = 0;
  std::optional<std::vector<std::uint8_t>> firmware;  // the file's bytes, read at config time
  HapticLimits limits;
  double countsPerNm = 10000;
  int reconnectMs = 1000;
  UploadTiming uploadTiming;  // not a rig key: libnifalcon's 1 s per echo
};

// Firmware uploads tried before connect() gives up (libnifalcon's FalconCLIBase: 10).
constexpr int kFirmwareAttempts = 10;

// Replies missing in a row before the device counts as gone: a Falcon that lost
// power keeps its USB side (the FT232 is bus-powered) but its firmware stops answering.
constexpr int kMaxSilentExchanges = 50;

using FalconOpener = std::function<Result<std::unique_ptr<FalconUsb>>(int index)>;

// Not thread-safe: one thread (the servo loop) calls readState/commandForce.
class FalconDevice final : public HapticDevice {
 public:
  // `reopen` finds the device again after it was lost (none: it stays lost).
  FalconDevice(std::string name, std::unique_ptr<FalconUsb> usb, FalconConfig config, FalconOpener reopen = {});

  // Streaming mode, then the firmware if the device does not answer without it.
  Status connect();

  DeviceState state() const override { return life_.state(); }
  Status start() override;
  Status stop() override;
  std::string describe() const override;
  const HapticLimits& limits() const override { return config_.limits; }
  // The HAL's chain is serial; a delta robot has none to draw (the renderer hides nothing).
  const KinematicChain& kinematics() const override { return chain_; }
  Result<HapticState> readState() override;
  Result<Eigen::Vector3d> commandForce(const Eigen::Vector3d& forceN) override;

  bool homed() const { return reply_ && reply_->homed == 0x7; }
  const Command& lastCommand() const { return command_; }
  int reconnects() const { return reconnects_; }

 private:
  Status exchange();
  Status loadFirmware();
  Status gone(const Error& e);
  void tryReconnect();
  void updateLeds();

  Lifecycle life_;
  std::unique_ptr<FalconUsb> usb_;
  FalconConfig config_;
  KinematicChain chain_;
  ReplyStream stream_;
  Command command_;
  std::optional<Reply> reply_;
  std::optional<Error> disconnected_;
  int silent_ = 0;
  Eigen::Vector3d position_ = workspaceCentre();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d applied_ = Eigen::Vector3d::Zero();
  Angles theta_{};
  TimestampNs lastRead_ = -1;
  FalconOpener reopen_;
  TimestampNs nextReconnect_ = -1;
  int reconnects_ = 0;
  std::shared_ptr<spdlog::logger> log_;
};

void registerFalcon(DeviceRegistry& registry, FalconOpener opener = openLibusbFalcon);

}  // namespace imp::drivers::falcon
