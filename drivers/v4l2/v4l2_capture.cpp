#include "drivers/v4l2/v4l2_capture.hpp"

#include <linux/videodev2.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "hal/camera_rate.hpp"

namespace imp::drivers {

std::uint32_t fourcc(const std::string& c) {
  if (c.size() != 4) return 0;
  return v4l2_fourcc(c[0], c[1], c[2], c[3]);
}

Result<int> V4l2Capture::xioctl(unsigned long request, void* arg, const char* name) {
  if (io_->ioctl(fd_, request, arg) == 0) return 0;
  return std::unexpected(ioctlError(errno, name));
}

Error V4l2Capture::ioctlError(int err, const char* name) const {
  const ErrorCode code = err == ENODEV || err == EIO ? ErrorCode::Disconnected
                         : err == EAGAIN              ? ErrorCode::Timeout
                         : err == EINVAL              ? ErrorCode::Unsupported
                                                      : ErrorCode::Io;
  return Error{code, device_ + ": " + name + ": " + std::strerror(err)};
}

Result<std::unique_ptr<V4l2Capture>> V4l2Capture::open(std::shared_ptr<V4l2Io> io, const CaptureConfig& c) {
  const int fd = io->open(c.device.c_str());
  if (fd < 0)
    return fail(errno == ENOENT ? ErrorCode::Disconnected : ErrorCode::Io, c.device + ": cannot open: " + std::strerror(errno));
  std::unique_ptr<V4l2Capture> cap(new V4l2Capture(io, fd, c.device));
  v4l2_capability caps{};
  if (auto r = cap->xioctl(VIDIOC_QUERYCAP, &caps, "VIDIOC_QUERYCAP"); !r) return std::unexpected(r.error());
  const std::uint32_t dc = caps.capabilities & V4L2_CAP_DEVICE_CAPS ? caps.device_caps : caps.capabilities;
  if (!(dc & V4L2_CAP_VIDEO_CAPTURE) || !(dc & V4L2_CAP_STREAMING))
    return fail(ErrorCode::Unsupported, c.device + ": not a streaming video capture device");
  if (auto s = cap->negotiate(c); !s) return std::unexpected(s.error());
  if (auto s = cap->mapBuffers(std::max(4, c.buffers)); !s) return std::unexpected(s.error());
  return cap;
}

Status V4l2Capture::negotiate(const CaptureConfig& c) {
  const std::uint32_t wanted = fourcc(c.format);
  if (wanted != V4L2_PIX_FMT_YUYV && wanted != V4L2_PIX_FMT_MJPEG)
    return fail(ErrorCode::InvalidArgument, device_ + ": format '" + c.format + "' (supported: YUYV, MJPG)");
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<std::uint32_t>(c.width);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(c.height);
  fmt.fmt.pix.pixelformat = wanted;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (auto r = xioctl(VIDIOC_S_FMT, &fmt, "VIDIOC_S_FMT"); !r) return std::unexpected(r.error());
  if (fmt.fmt.pix.pixelformat != wanted || fmt.fmt.pix.width != static_cast<std::uint32_t>(c.width) ||
      fmt.fmt.pix.height != static_cast<std::uint32_t>(c.height))
    return fail(ErrorCode::Unsupported, device_ + ": asked for " + c.format + " " + std::to_string(c.width) + "x" +
                                            std::to_string(c.height) + ", the driver offers " +
                                            std::to_string(fmt.fmt.pix.width) + "x" + std::to_string(fmt.fmt.pix.height));
  width_ = static_cast<int>(fmt.fmt.pix.width);
  height_ = static_cast<int>(fmt.fmt.pix.height);
  stride_ = fmt.fmt.pix.bytesperline ? fmt.fmt.pix.bytesperline : static_cast<std::size_t>(width_) * 2;
  pixelFormat_ = wanted;
  if (auto s = negotiateRate(c.fps); !s) return s;
  return applyControls(*io_, fd_, device_, withManualModes(c.controls));
}

// S_PARM asks, G_PARM tells: the driver answers with the nearest interval its frame
// descriptor lists (uvc_v4l2.c: uvc_v4l2_set_streamparm -> uvc_try_frame_interval), and
// OpenCV's cap_v4l.cpp reads it back the same way. A driver without
// V4L2_CAP_TIMEPERFRAME has one fixed rate and reports none.
Status V4l2Capture::negotiateRate(double fps) {
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe = {1000, static_cast<std::uint32_t>(std::lround(fps * 1000))};
  if (io_->ioctl(fd_, VIDIOC_S_PARM, &parm) != 0 && errno == ENODEV)
    return fail(ErrorCode::Disconnected, device_ + ": VIDIOC_S_PARM: " + std::strerror(errno));
  v4l2_streamparm now{};
  now.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (io_->ioctl(fd_, VIDIOC_G_PARM, &now) != 0 || !(now.parm.capture.capability & V4L2_CAP_TIMEPERFRAME)) return {};
  const v4l2_fract t = now.parm.capture.timeperframe;
  fps_ = t.numerator ? static_cast<double>(t.denominator) / t.numerator : 0;
  return {};
}

Status V4l2Capture::mapBuffers(int count) {
  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(count);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (auto r = xioctl(VIDIOC_REQBUFS, &req, "VIDIOC_REQBUFS"); !r) return std::unexpected(r.error());
  if (req.count < 2) return fail(ErrorCode::Unsupported, device_ + ": the driver gave " + std::to_string(req.count) + " buffers");
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = i;
    if (auto r = xioctl(VIDIOC_QUERYBUF, &buf, "VIDIOC_QUERYBUF"); !r) return std::unexpected(r.error());
    void* p = io_->mmap(buf.length, fd_, static_cast<off_t>(buf.m.offset));
    if (p == MAP_FAILED) return fail(ErrorCode::Io, device_ + ": mmap of buffer " + std::to_string(i) + " failed");
    maps_.emplace_back(p, buf.length);
  }
  return {};
}

Status V4l2Capture::start() {
  for (std::size_t i = 0; i < maps_.size(); ++i)
    if (auto s = requeue(static_cast<int>(i)); !s) return s;
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (io_->ioctl(fd_, VIDIOC_STREAMON, &type) != 0) {
    // uvc_video.c (uvc_video_start_transfer): EIO is "no fast enough alt setting for the
    // requested bandwidth" - the camera is there, the USB bus is full. Not a disconnect.
    if (errno == EIO)
      return fail(ErrorCode::Unsupported, device_ + ": VIDIOC_STREAMON: not enough USB bandwidth for " +
                                              std::to_string(width_) + "x" + std::to_string(height_) + " (" +
                                              (pixelFormat_ == V4L2_PIX_FMT_YUYV ? "YUYV" : "MJPG") +
                                              "); two cameras on one USB controller need MJPG, a smaller size or "
                                              "rate, or the cameras on separate controllers");
    return std::unexpected(ioctlError(errno, "VIDIOC_STREAMON"));
  }
  streaming_ = true;
  return {};
}

Status V4l2Capture::stop() {
  if (!streaming_) return {};
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  streaming_ = false;
  if (auto r = xioctl(VIDIOC_STREAMOFF, &type, "VIDIOC_STREAMOFF"); !r) return std::unexpected(r.error());
  return {};
}

// A buffer flagged V4L2_BUF_FLAG_ERROR holds a frame the driver knows is damaged: uvcvideo
// delivers them (uvc_queue.c: vb2_buffer_done(..., VB2_BUF_STATE_ERROR) when a payload
// header had UVC_STREAM_ERR or the frame came short, since nodrop=1 is the module's
// default, uvc_driver.c). It goes back to the driver unseen and is counted.
Result<CapturedBuffer> V4l2Capture::dequeue(int timeoutMs) {
  const TimestampNs deadline = monotonicNowNs() + static_cast<TimestampNs>(timeoutMs) * 1'000'000;
  for (int waitMs = timeoutMs;; waitMs = static_cast<int>(std::max<TimestampNs>(0, deadline - monotonicNowNs()) / 1'000'000)) {
    const int ready = io_->poll(fd_, waitMs);
    if (ready == 0) return fail(ErrorCode::Timeout, noFrameWithin(device_, timeoutMs / 1000.0, fps_));
    if (ready < 0) return fail(ErrorCode::Io, device_ + ": poll: " + std::strerror(errno));
    auto got = dequeueOnce();
    if (!got) return std::unexpected(got.error());
    if (*got) return **got;
    if (waitMs == 0) return fail(ErrorCode::Timeout, device_ + ": no good frame within " + std::to_string(timeoutMs) + " ms");
  }
}

Result<std::optional<CapturedBuffer>> V4l2Capture::dequeueOnce() {
  v4l2_buffer buf{};
  buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf.memory = V4L2_MEMORY_MMAP;
  if (auto r = xioctl(VIDIOC_DQBUF, &buf, "VIDIOC_DQBUF"); !r) return std::unexpected(r.error());
  if (buf.index >= maps_.size()) return fail(ErrorCode::Io, device_ + ": driver returned buffer " + std::to_string(buf.index));
  if (buf.flags & V4L2_BUF_FLAG_ERROR) {
    ++errorFrames_;
    if (auto s = requeue(static_cast<int>(buf.index)); !s) return std::unexpected(s.error());
    return std::nullopt;
  }
  monotonic_ = (buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  CapturedBuffer out;
  out.index = static_cast<int>(buf.index);
  out.data = static_cast<const std::uint8_t*>(maps_[buf.index].first);
  out.bytes = std::min<std::size_t>(buf.bytesused, maps_[buf.index].second);
  // A driver without monotonic timestamps gets the dequeue time instead: one clock everywhere.
  out.timestamp = monotonic_ ? static_cast<TimestampNs>(buf.timestamp.tv_sec) * 1'000'000'000 + buf.timestamp.tv_usec * 1000
                             : monotonicNowNs();
  out.sequence = buf.sequence;
  return out;
}

Status V4l2Capture::requeue(int index) {
  v4l2_buffer buf{};
  buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf.memory = V4L2_MEMORY_MMAP;
  buf.index = static_cast<std::uint32_t>(index);
  if (auto r = xioctl(VIDIOC_QBUF, &buf, "VIDIOC_QBUF"); !r) return std::unexpected(r.error());
  return {};
}

V4l2Capture::~V4l2Capture() {
  (void)stop();
  for (auto [p, len] : maps_) io_->munmap(p, len);
  io_->close(fd_);
}

}  // namespace imp::drivers
