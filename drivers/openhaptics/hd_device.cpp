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

std::string HdDevice::describe() const {
  char text[200];
  std::snprintf(text, sizeof text, "OpenHaptics device '%s' via %s, max force %.2g N",
                config_.device.empty() ? "default" : config_.device.c_str(), config_.library.c_str(), config_.limits.maxForceN);
  return text;
}

HDCallbackCode HdDevice::servoCallback(void* self) { return static_cast<HdDevice*>(self)->servo(); }

// One HD servo tick: state out, force in. The first error stops the callback (a
// device that reports a communication or force error gets no more force).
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
  force_.refresh();
  const bool on = forceOn_.load(std::memory_order_acquire);
  const Eigen::Vector3d f = on ? force_.front() : Eigen::Vector3d::Zero();
  api_.setDoublev(HD_CURRENT_FORCE, f.data());
  api_.endFrame(handle_);
  HDErrorInfo e = api_.getError();
  if (e.errorCode != HD_SUCCESS && firstError_.errorCode == HD_SUCCESS) firstError_ = e;
  s.error = firstError_;
  state_.publish();
  return firstError_.errorCode == HD_SUCCESS ? HD_CALLBACK_CONTINUE : HD_CALLBACK_DONE;
}

Result<HapticState> HdDevice::readState() {
  if (auto s = life_.require(DeviceState::Running, "readState"); !s) return std::unexpected(s.error());
  state_.refresh();
  const HdSnapshot& s = state_.front();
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
  applied_ = clampForce(forceN, config_.limits.maxForceN);
  force_.back() = applied_;
  force_.publish();
  return applied_;
}

}  // namespace imp::drivers::openhaptics
