#pragma once
// One eye of the V4L2 stereo camera, as a device that may vanish: a USB camera that
// is unplugged (or whose hub resets) fails with ENODEV/EIO; the eye then closes its
// capture and reopens it by the configured path - a /dev/v4l/by-id link names the
// same camera whatever /dev/videoN it comes back as - with the same mode, trying at
// exponentially growing intervals so that a camera that stays away costs nothing.
#include <algorithm>
#include <functional>
#include <memory>
#include <string>

#include "drivers/v4l2/v4l2_capture.hpp"

namespace imp::drivers {

using V4l2Clock = std::function<TimestampNs()>;

// When to try again: `first` after the loss, then twice as long after each failure, up to `max`.
class ReopenBackoff {
 public:
  ReopenBackoff(TimestampNs first, TimestampNs max) : first_(first), max_(std::max(first, max)) {}
  void lost(TimestampNs now) { delay_ = first_, next_ = now + delay_; }
  void failed(TimestampNs now) { delay_ = std::min(delay_ * 2, max_), next_ = now + delay_; }
  bool due(TimestampNs now) const { return now >= next_; }
  TimestampNs nextTryAt() const { return next_; }
  TimestampNs delay() const { return delay_; }

 private:
  TimestampNs first_, max_, delay_ = 0, next_ = 0;
};

class V4l2Eye {
 public:
  V4l2Eye(std::string name, std::shared_ptr<V4l2Io> io, CaptureConfig config, std::unique_ptr<V4l2Capture> capture,
          ReopenBackoff backoff)
      : name_(std::move(name)), io_(std::move(io)), config_(std::move(config)), capture_(std::move(capture)),
        backoff_(backoff) {}

  bool present() const { return capture_ != nullptr; }
  V4l2Capture& capture() { return *capture_; }
  const V4l2Capture& capture() const { return *capture_; }
  // The configured path: what the eye is reopened by.
  const std::string& device() const { return config_.device; }

  // The device vanished: closes it (its mapped buffers go with it) and schedules reopening.
  void lost(TimestampNs now, const Error& why, bool otherEyeOn);
  // Reopens when the back-off says it is time; starts streaming when `streaming`.
  // True when the eye is present again.
  bool reopenIfDue(TimestampNs now, bool streaming);

 private:
  std::string name_;  // "left", "right"
  std::shared_ptr<V4l2Io> io_;
  CaptureConfig config_;
  std::unique_ptr<V4l2Capture> capture_;
  ReopenBackoff backoff_;
  int tries_ = 0;  // since the last loss
};

}  // namespace imp::drivers
