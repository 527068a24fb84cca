#include "drivers/openhaptics/hd_device.hpp"

#include <chrono>
#include <cstdio>
#include <thread>

namespace imp::drivers::openhaptics {

HdDevice::HdDevice(std::string name, HdApi api, HHD handle, HdConfig config)
    : life_(std::move(name)), api_(api), handle_(handle), config_(std::move(config)) {
  state_.reset(HdSnapshot{});
  force_.reset(Eigen::Vector3d::Zero());
}

HdDevice::~HdDevice() {
  if (life_.state() == DeviceState::Running) (void)stop();
  api_.disableDevice(handle_);
  // libHD stays loaded: its threads may outlive the handle, and unloading it under them would crash.
}

Status HdDevice::start() {
  if (auto s = life_.toRunning(); !s) return s;
  force_.back() = Eigen::Vector3d::Zero();
  force_.publish();
  applied_.setZero();
  // The scheduler is not running here: its thread's state can be reset.
  fatal_ = HDErrorInfo{HD_SUCCESS, 0, 0};
  zeroNextFrame_ = false;
  calibration_ = 0;
  ticks_ = 0;
  api_.makeCurrentDevice(handle_);
  api_.enable(HD_FORCE_OUTPUT);
  callback_ = api_.scheduleAsynchronous(&HdDevice::servoCallback, this, HD_DEFAULT_SCHEDULER_PRIORITY);
  scheduled_ = true;
  forceOn_.store(true, std::memory_order_release);
  api_.startScheduler();
  HDErrorInfo e = api_.getError();
  if (e.errorCode != HD_SUCCESS) {
    (void)stop();
    return fail(ErrorCode::Io, "device '" + life_.name() + "': hdStartScheduler: " + describeHdError(api_, e));
  }
  // The first readState() should see a real tick, not the empty slot.
  const TimestampNs deadline = monotonicNowNs() + config_.staleNs;
  while (monotonicNowNs() < deadline) {
    if (state_.refresh() && state_.front().timestamp != 0) return {};
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return {};  // readState() reports the silence as Disconnected
}

Status HdDevice::stop() {
  if (auto s = life_.toStopped(); !s) return s;
  forceOn_.store(false, std::memory_order_release);  // the callback writes zero from now on
  api_.stopScheduler();
  if (scheduled_) api_.unschedule(callback_), scheduled_ = false;
  return {};
}

namespace {

// Errors read per check: hdGetError pops a stack (most recent first, hdDevice.h), and
// a tick should not spin on a library that never returns HD_SUCCESS.
constexpr int kMaxErrorsPerCheck = 16;
// Calibration asked every this many ticks (and at the first): 0.1 s at 1 kHz.
constexpr long kCalibrationCheckTicks = 100;

const char* calibrationText(HDenum c) {
  switch (c) {
    case HD_CALIBRATION_OK: return "calibrated";
    case HD_CALIBRATION_NEEDS_UPDATE: return "calibration needs an update";
    case HD_CALIBRATION_NEEDS_MANUAL_INPUT: return "calibration needs manual input (put the stylus in its inkwell), no force until then";
    default: return "calibration not checked yet";
  }
}

}  // namespace

std::string HdDevice::describe() const {
  char text[400];
  const char* last = hdErrorName(seen_.lastForceError);
  std::snprintf(text, sizeof text,
                "OpenHaptics device '%s' via %s, max force %.2g N (device: %.2g N peak, %.2g N continuous), %s, "
                "%ld force errors recovered%s%s",
                config_.device.empty() ? "default" : config_.device.c_str(), config_.library.c_str(), config_.limits.maxForceN,
                config_.nominalMaxForceN, config_.nominalContinuousForceN, calibrationText(seen_.calibration),
                seen_.forceErrors, last ? ", last " : "", last ? last : "");
  return text;
}

HDCallbackCode HdDevice::servoCallback(void* self) { return static_cast<HdDevice*>(self)->servo(); }

// Sorts what hdGetError has (hd_api.hpp's classifyHdError): a force error zeroes the
// next frame's force, a fatal one is kept and ends the callback, the rest are counted.
void HdDevice::drainErrors() {
  for (int i = 0; i < kMaxErrorsPerCheck; ++i) {
    const HDErrorInfo e = api_.getError();
    if (e.errorCode == HD_SUCCESS) return;
    switch (classifyHdError(e.errorCode)) {
      case HdErrorKind::Force:
        ++forceErrors_, lastForceError_ = e.errorCode, zeroNextFrame_ = true;
        break;
      case HdErrorKind::Fatal:
        if (fatal_.errorCode == HD_SUCCESS) fatal_ = e;
        break;
      case HdErrorKind::Other:
        ++otherErrors_, lastOtherError_ = e.errorCode;
        break;
    }
  }
}

// Inside the frame, on the scheduler thread, as the SDK's calibration examples do it.
// Encoder-reset devices are not updated here: that style resets the encoders to
// wherever the stylus is, so it needs the user to hold it in the reset pose.
void HdDevice::checkCalibration() {
  if (ticks_++ % kCalibrationCheckTicks != 0 && calibration_ == HD_CALIBRATION_OK) return;
  calibration_ = api_.checkCalibration();
  const bool automatic = config_.calibrationStyle == HD_CALIBRATION_AUTO || config_.calibrationStyle == HD_CALIBRATION_INKWELL;
  if (calibration_ == HD_CALIBRATION_NEEDS_UPDATE && automatic) {
    api_.updateCalibration(static_cast<HDenum>(config_.calibrationStyle));
    calibration_ = api_.checkCalibration();
  }
}

// One HD servo tick: state out, force in. The force is zero while stopped, while the
// calibration is not OK and for the frame after a force error (hduIsForceError's
// codes: the SDK's examples stop rendering that force and go on).
HDCallbackCode HdDevice::servo() {
  api_.beginFrame(handle_);
  HdSnapshot& s = state_.back();
  s.timestamp = monotonicNowNs();
  api_.getDoublev(HD_CURRENT_POSITION, s.position);
  api_.getDoublev(HD_CURRENT_VELOCITY, s.velocity);
  api_.getDoublev(HD_CURRENT_TRANSFORM, s.transform);
  api_.getDoublev(HD_CURRENT_JOINT_ANGLES, s.joints);
  api_.getDoublev(HD_CURRENT_GIMBAL_ANGLES, s.gimbal);
  api_.getIntegerv(HD_CURRENT_BUTTONS, &s.buttons);
  checkCalibration();
  drainErrors();  // what beginFrame and the reads raised counts for this frame
  const bool skip = zeroNextFrame_;
  zeroNextFrame_ = false;
  force_.refresh();
  const bool on = forceOn_.load(std::memory_order_acquire) && calibration_ == HD_CALIBRATION_OK && !skip;
  const Eigen::Vector3d f = on ? force_.front() : Eigen::Vector3d::Zero();
  api_.setDoublev(HD_CURRENT_FORCE, f.data());
  api_.endFrame(handle_);
  drainErrors();  // what endFrame raised zeroes the next one
  s.error = fatal_;
  s.calibration = calibration_;
  s.forceErrors = forceErrors_, s.otherErrors = otherErrors_;
  s.lastForceError = lastForceError_, s.lastOtherError = lastOtherError_;
  state_.publish();
  return fatal_.errorCode == HD_SUCCESS ? HD_CALLBACK_CONTINUE : HD_CALLBACK_DONE;
}

Result<HapticState> HdDevice::readState() {
  if (auto s = life_.require(DeviceState::Running, "readState"); !s) return std::unexpected(s.error());
  state_.refresh();
  const HdSnapshot& s = state_.front();
  seen_ = s;
  if (s.error.errorCode != HD_SUCCESS)
    return fail(ErrorCode::Disconnected, "device '" + life_.name() + "': the HD scheduler stopped on " + describeHdError(api_, s.error));
  const TimestampNs now = monotonicNowNs();
  if (s.timestamp == 0 || now - s.timestamp > config_.staleNs)
    return fail(ErrorCode::Disconnected, "device '" + life_.name() + "': no HD servo tick for " +
                                             std::to_string((now - s.timestamp) / 1'000'000) + " ms (stale_ms)");
  HapticState out;
  out.timestamp = s.timestamp;
  out.jointCount = 6;
  for (int i = 0; i < 3; ++i) out.jointAngles[i] = s.joints[i], out.jointAngles[3 + i] = s.gimbal[i];
  Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix4d>(s.transform);  // column-major, as Eigen
  out.T_base_tip.linear() = m.topLeftCorner<3, 3>();
  out.T_base_tip.translation() = Eigen::Vector3d(s.position[0], s.position[1], s.position[2]) * 1e-3;
  out.tipVelocity = Eigen::Vector3d(s.velocity[0], s.velocity[1], s.velocity[2]) * 1e-3;
  out.appliedForce = applied_;
  out.buttons = static_cast<std::uint32_t>(s.buttons);
  return out;
}

Result<Eigen::Vector3d> HdDevice::commandForce(const Eigen::Vector3d& forceN) {
  if (auto s = life_.require(DeviceState::Running, "commandForce"); !s) return std::unexpected(s.error());
  // Uncalibrated, the pose is off and the callback sends nothing: nothing is applied.
  applied_ = seen_.calibration == HD_CALIBRATION_OK ? clampForce(forceN, config_.limits.maxForceN) : Eigen::Vector3d::Zero();
  force_.back() = applied_;
  force_.publish();
  return applied_;
}

}  // namespace imp::drivers::openhaptics
