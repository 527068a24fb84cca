#include <string>

#include "hal/image.hpp"
#include "hal/lifecycle.hpp"
#include "hal/result.hpp"

namespace imp {

const char* toString(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return "invalid argument";
    case ErrorCode::InvalidState: return "invalid state";
    case ErrorCode::NotFound: return "not found";
    case ErrorCode::Disconnected: return "disconnected";
    case ErrorCode::Timeout: return "timeout";
    case ErrorCode::Io: return "i/o error";
    case ErrorCode::Unsupported: return "unsupported";
    case ErrorCode::Internal: return "internal error";
  }
  return "error";
}

const char* toString(PixelFormat f) {
  switch (f) {
    case PixelFormat::Gray8: return "GRAY8";
    case PixelFormat::Rgb8: return "RGB8";
    case PixelFormat::Bgr8: return "BGR8";
    case PixelFormat::Rgba8: return "RGBA8";
    case PixelFormat::Yuyv: return "YUYV";
  }
  return "?";
}

const char* toString(DeviceState s) {
  switch (s) {
    case DeviceState::Configured: return "configured";
    case DeviceState::Running: return "running";
    case DeviceState::Stopped: return "stopped";
  }
  return "?";
}

Status Lifecycle::require(DeviceState needed, const char* operation) const {
  if (state_ == needed) return {};
  return fail(ErrorCode::InvalidState, "device '" + name_ + "': " + operation + "() needs state " +
                                           toString(needed) + ", but it is " + toString(state_));
}

Status Lifecycle::requireNot(DeviceState forbidden, const char* operation) const {
  if (state_ != forbidden) return {};
  return fail(ErrorCode::InvalidState, "device '" + name_ + "': " + operation +
                                           "() is not allowed while " + toString(state_));
}

Status Lifecycle::toRunning() {
  if (auto s = requireNot(DeviceState::Running, "start"); !s) return s;
  state_ = DeviceState::Running;
  return {};
}

Status Lifecycle::toStopped() {
  if (auto s = require(DeviceState::Running, "stop"); !s) return s;
  state_ = DeviceState::Stopped;
  return {};
}

}  // namespace imp

#include "hal/haptic_device.hpp"

namespace imp {

std::vector<Eigen::Isometry3d> linkPoses(const KinematicChain& chain,
                                         const std::array<double, kMaxHapticJoints>& joints) {
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(chain.links.size());
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < chain.links.size(); ++i) {
    const HapticLink& link = chain.links[i];
    if (i > 0) t.translate(chain.links[i - 1].end);
    t.translate(link.offset);
    const double q = i < joints.size() ? joints[i] : 0.0;
    t.rotate(Eigen::AngleAxisd(q, link.axis.normalized()));
    poses.push_back(t);
  }
  return poses;
}

}  // namespace imp
