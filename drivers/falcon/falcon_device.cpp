#include "drivers/falcon/falcon_device.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "drivers/falcon/falcon_firmware.hpp"
#include "runtime/core/log.hpp"

namespace imp::drivers::falcon {
namespace {

constexpr int kReadTimeoutMs = 2;
constexpr int kProbeExchanges = 20;
constexpr double kMaxMotorCounts = 4095;

// Motor counts for the arm torques (N m); one motor past the DAC's range scales all
// three together (libnifalcon's FalconKinematicStamper::getForces), since clamping
// one alone would turn the force. Returns the scale applied (1: none).
double torqueToCounts(const Eigen::Vector3d& tau, double countsPerNm, std::array<std::int16_t, 3>& motor) {
  // The motors' sign is opposite to theta (libnifalcon's convention).
  const Eigen::Vector3d counts = -tau * countsPerNm;
  const double largest = counts.cwiseAbs().maxCoeff();
  const double scale = largest > kMaxMotorCounts ? kMaxMotorCounts / largest : 1.0;
  for (std::size_t i = 0; i < 3; ++i) motor[i] = static_cast<std::int16_t>(std::lround(counts[static_cast<Eigen::Index>(i)] * scale));
  return scale;
}

}  // namespace

FalconDevice::FalconDevice(std::string name, std::unique_ptr<FalconUsb> usb, FalconConfig config, FalconOpener reopen)
    : life_(std::move(name)), usb_(std::move(usb)), config_(std::move(config)), reopen_(std::move(reopen)), log_(log::get("falcon")) {
  updateLeds();
}

Status FalconDevice::connect() {
  if (auto s = setStreamingMode(*usb_); !s) return s;
  for (int i = 0; i < kProbeExchanges && !reply_; ++i)
    if (auto s = exchange(); !s) return s;
  if (reply_) return {};
  if (!config_.firmware)
    return fail(ErrorCode::NotFound, "firmware: the Falcon answers no packets, so it has no firmware loaded; set "
                                     "firmware to the path of Novint's firmware file (imp does not ship it)");
  if (auto s = loadFirmware(); !s) return s;
  silent_ = 0;
  for (int i = 0; i < kProbeExchanges && !reply_; ++i)
    if (auto s = exchange(); !s) return s;
  if (!reply_) return fail(ErrorCode::Io, "Falcon: firmware uploaded but the device answers no packets");
  return {};
}

Status FalconDevice::start() {
  if (auto s = life_.toRunning(); !s) return s;
  command_.motor = {0, 0, 0};
  applied_.setZero();
  return {};
}

Status FalconDevice::stop() {
  if (auto s = life_.toStopped(); !s) return s;
  command_.motor = {0, 0, 0};  // a stopped device holds no force
  applied_.setZero();
  if (!disconnected_) (void)exchange();
  return {};
}

std::string FalconDevice::describe() const {
  char text[200];
  std::snprintf(text, sizeof text, "Novint Falcon #%d (%s), max force %.2g N, %s, reconnected %d times",
                config_.index, usb_ ? usb_->describe().c_str() : "not on the bus", config_.limits.maxForceN,
                disconnected_ ? "disconnected" : (homed() ? "homed" : "not homed yet"), reconnects_);
  return text;
}

// Red until all three motors have found their index; then green. The homing-mode bit
// goes out in every packet, homed or not: the firmware keeps the device homed only
// while it sees the bit (libnifalcon's FalconFirmware.h, "Homing Mode"; its CLI base
// sets it for good). Cleared, homed() would drop and forces with it.
void FalconDevice::updateLeds() {
  command_.homing = true;
  command_.leds = homed() ? kLedGreen : kLedRed;
}

// The upload, tried up to kFirmwareAttempts times with the device closed and opened
// again in between, as libnifalcon's FalconCLIBase::initFalcon does (10 tries): after
// a power cycle the bootloader often misses the first DTR pulse or a chunk.
Status FalconDevice::loadFirmware() {
  std::string first, last;
  int attempt = 0;
  while (++attempt <= kFirmwareAttempts) {
    auto s = uploadFirmware(*usb_, *config_.firmware, config_.uploadTiming);
    if (s) {
      if (attempt > 1) log_->info("Falcon #{}: firmware uploaded on attempt {}", config_.index, attempt);
      return {};
    }
    last = s.error().message;
    if (first.empty()) first = last;
    log_->warn("Falcon #{}: firmware upload attempt {}/{} failed: {}", config_.index, attempt, kFirmwareAttempts, last);
    if (attempt == kFirmwareAttempts || !reopen_) break;
    usb_.reset();  // released before the same device is opened again
    auto usb = reopen_(config_.index);
    if (!usb) return fail(ErrorCode::Disconnected, "Falcon firmware upload: attempt " + std::to_string(attempt) + " failed (" + last +
                                                       ") and the Falcon did not open again: " + usb.error().message);
    usb_ = std::move(*usb);
  }
  return fail(ErrorCode::Io, "Falcon firmware upload failed " + std::to_string(std::min(attempt, kFirmwareAttempts)) +
                                 " times (first: " + first + "; last: " + last +
                                 "); check that `firmware` is Novint's file and that the Falcon's power supply is plugged in");
}

Status FalconDevice::gone(const Error& e) {
  disconnected_ = Error{ErrorCode::Disconnected, "device '" + life_.name() + "': Falcon disconnected: " + e.message};
  return std::unexpected(*disconnected_);
}

// Looks for the lost device again, at most every reconnect_ms. What the old one reported
// (pose, homing, the force it held) is dropped: its encoders are relative, so the new one
// homes again before a force goes out.
void FalconDevice::tryReconnect() {
  const TimestampNs now = monotonicNowNs();
  if (!reopen_ || (nextReconnect_ >= 0 && now < nextReconnect_)) return;
  nextReconnect_ = now + static_cast<TimestampNs>(config_.reconnectMs) * 1'000'000;
  usb_.reset();  // a Falcon that only lost power is still on the bus: its interface is released first
  auto usb = reopen_(config_.index);
  if (!usb) return;  // not back on the bus yet
  const Error lost = *disconnected_;
  usb_ = std::move(*usb);
  disconnected_.reset();
  stream_ = ReplyStream{};
  reply_.reset();
  silent_ = 0;
  lastRead_ = -1;
  velocity_.setZero();
  applied_.setZero();
  command_.motor = {0, 0, 0};
  if (auto s = connect(); !s) {
    disconnected_ = Error{ErrorCode::Disconnected, lost.message + "; found again but " + s.error().message};
    return;
  }
  ++reconnects_;
}

Status FalconDevice::exchange() {
  if (disconnected_) return std::unexpected(*disconnected_);
  updateLeds();
  const Packet out = encodeCommand(command_);
  if (auto s = usb_->write(out); !s) return gone(s.error());
  std::array<std::uint8_t, 64> buf{};
  auto n = usb_->read(buf, kReadTimeoutMs);
  if (!n) return gone(n.error());
  if (*n > 2) {
    if (auto r = stream_.feed(std::span<const std::uint8_t>(buf.data() + 2, *n - 2))) {
      reply_ = r;
      silent_ = 0;
      return {};
    }
  }
  if (++silent_ >= kMaxSilentExchanges && reply_)
    return gone({ErrorCode::Disconnected, "no reply from the firmware for " + std::to_string(silent_) + " packets (power lost?)"});
  return {};
}

Result<HapticState> FalconDevice::readState() {
  if (auto s = life_.require(DeviceState::Running, "readState"); !s) return std::unexpected(s.error());
  if (disconnected_) tryReconnect();
  if (auto s = exchange(); !s) return std::unexpected(s.error());
  const TimestampNs now = monotonicNowNs();
  HapticState st;
  st.timestamp = now;
  st.jointCount = 3;
  if (reply_) {
    for (std::size_t i = 0; i < 3; ++i) theta_[i] = encoderToAngle(reply_->encoder[i]);
    const Eigen::Vector3d last = position_;
    if (auto p = forwardKinematics(theta_, &last)) position_ = *p;
    if (lastRead_ >= 0 && now > lastRead_) velocity_ = (position_ - last) / nsToSeconds(now - lastRead_);
    st.buttons = reply_->buttons;
  }
  lastRead_ = now;
  for (std::size_t i = 0; i < 3; ++i) st.jointAngles[i] = theta_[i];
  st.T_base_tip.translation() = position_;
  st.tipVelocity = velocity_;
  st.appliedForce = applied_;
  return st;
}

Result<Eigen::Vector3d> FalconDevice::commandForce(const Eigen::Vector3d& forceN) {
  if (auto s = life_.require(DeviceState::Running, "commandForce"); !s) return std::unexpected(s.error());
  if (disconnected_) return std::unexpected(*disconnected_);
  const Eigen::Vector3d f = clampForce(forceN, config_.limits.maxForceN);
  auto j = homed() ? jacobian(theta_, position_) : Result<Eigen::Matrix3d>(fail(ErrorCode::InvalidState, "not homed"));
  if (!j) {  // unknown pose or a singular one: a force would push in an unknown direction
    command_.motor = {0, 0, 0};
    applied_.setZero();
    return applied_;
  }
  const Eigen::Vector3d tau = j->transpose() * f;  // N m at the three arm axes
  applied_ = f * torqueToCounts(tau, config_.countsPerNm, command_.motor);
  return applied_;
}

}  // namespace imp::drivers::falcon
