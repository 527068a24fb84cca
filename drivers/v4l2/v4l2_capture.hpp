#pragma once
// One V4L2 camera in mmap streaming: negotiates YUYV or MJPEG at a size and rate
// (S_PARM, then G_PARM for the rate the driver chose - it picks the nearest it has, as
// uvc_v4l2.c's uvc_v4l2_set_streamparm does), applies controls (v4l2_controls.hpp), maps
// >= 4 buffers and keeps them queued; a dequeued buffer is queued back as soon as its
// pixels are converted. Buffer timestamps are the driver's (CLOCK_MONOTONIC when it says
// so). Buffers the driver flags V4L2_BUF_FLAG_ERROR are requeued unseen and counted.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "drivers/v4l2/v4l2_controls.hpp"
#include "drivers/v4l2/v4l2_io.hpp"
#include "hal/clock.hpp"
#include "hal/result.hpp"

namespace imp::drivers {

struct CaptureConfig {
  std::string device;         // /dev/videoN or a stable /dev/v4l/by-id/... link
  int width = 800, height = 600;
  double fps = 30;
  std::string format = "YUYV";  // or "MJPG"
  int buffers = 4;
  std::vector<CameraControl> controls;  // as configured; the auto modes are added in front
};

struct CapturedBuffer {
  int index = -1;
  const std::uint8_t* data = nullptr;
  std::size_t bytes = 0;
  TimestampNs timestamp = 0;
  std::uint32_t sequence = 0;
};

class V4l2Capture {
 public:
  static Result<std::unique_ptr<V4l2Capture>> open(std::shared_ptr<V4l2Io> io, const CaptureConfig& config);
  ~V4l2Capture();

  Status start();
  Status stop();
  // Waits up to timeoutMs for a filled buffer. Timeout, or Disconnected when the
  // device vanished (ENODEV). Error-flagged buffers are requeued and counted, not returned.
  Result<CapturedBuffer> dequeue(int timeoutMs);
  Status requeue(int index);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t stride() const { return stride_; }
  std::uint32_t pixelFormat() const { return pixelFormat_; }
  bool monotonicTimestamps() const { return monotonic_; }
  // The frame rate in force (G_PARM), which may differ from the one asked for; 0 when the
  // driver does not report one (no V4L2_CAP_TIMEPERFRAME).
  double fps() const { return fps_; }
  std::uint64_t errorFrames() const { return errorFrames_; }
  const std::string& device() const { return device_; }

 private:
  V4l2Capture(std::shared_ptr<V4l2Io> io, int fd, std::string device) : io_(std::move(io)), fd_(fd), device_(std::move(device)) {}
  Status negotiate(const CaptureConfig& c);
  Status negotiateRate(double fps);
  Result<std::optional<CapturedBuffer>> dequeueOnce();  // nullopt: an error frame, requeued
  Status mapBuffers(int count);
  Result<int> xioctl(unsigned long request, void* arg, const char* name);
  Error ioctlError(int err, const char* name) const;

  std::shared_ptr<V4l2Io> io_;
  int fd_;
  std::string device_;
  int width_ = 0, height_ = 0;
  std::size_t stride_ = 0;
  std::uint32_t pixelFormat_ = 0;
  bool monotonic_ = false;
  bool streaming_ = false;
  double fps_ = 0;
  std::uint64_t errorFrames_ = 0;
  std::vector<std::pair<void*, std::size_t>> maps_;
};

std::uint32_t fourcc(const std::string& code);

}  // namespace imp::drivers
