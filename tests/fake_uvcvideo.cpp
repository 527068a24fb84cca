#include "fake_uvcvideo.hpp"

#include <algorithm>
#include <climits>
#include <cstdlib>

namespace imp::fake {
namespace {

int setErrno(int e) {
  errno = e;
  return -1;
}

// uvc_v4l2.c, uvc_v4l2_try_format: the frame whose non-overlapping area with the request
// is smallest.
const FakeFrameSize& nearestSize(const FakeCamera& c, std::uint32_t rw, std::uint32_t rh) {
  const FakeFrameSize* best = &c.sizes.front();
  std::uint64_t bestD = ULLONG_MAX;
  for (const FakeFrameSize& f : c.sizes) {
    const std::uint64_t overlap = std::uint64_t{std::min(f.width, rw)} * std::min(f.height, rh);
    const std::uint64_t d = std::uint64_t{f.width} * f.height + std::uint64_t{rw} * rh - 2 * overlap;
    if (d < bestD) bestD = d, best = &f;
  }
  return *best;
}

const FakeFrameSize& sizeInForce(const FakeCamera& c) {
  for (const FakeFrameSize& f : c.sizes)
    if (static_cast<int>(f.width) == c.width && static_cast<int>(f.height) == c.height) return f;
  return c.sizes.front();
}

int setFormat(FakeCamera& c, v4l2_format& f) {
  f.fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;  // the only (so the default) format it streams
  const FakeFrameSize& size = nearestSize(c, f.fmt.pix.width, f.fmt.pix.height);
  c.width = static_cast<int>(size.width), c.height = static_cast<int>(size.height);
  f.fmt.pix.width = size.width, f.fmt.pix.height = size.height;
  f.fmt.pix.bytesperline = size.width * 2;
  c.pixfmt = f.fmt.pix.pixelformat;
  return 0;
}

// uvc_try_frame_interval for discrete intervals: the nearest one the frame lists.
int setRate(FakeCamera& c, v4l2_streamparm& p) {
  const v4l2_fract asked = p.parm.capture.timeperframe;
  const double askedS = asked.denominator ? static_cast<double>(asked.numerator) / asked.denominator : 0;
  std::uint32_t best = sizeInForce(c).fpsList.front();
  for (std::uint32_t fps : sizeInForce(c).fpsList)
    if (std::abs(1.0 / fps - askedS) < std::abs(1.0 / best - askedS)) best = fps;
  c.periodNs = 1'000'000'000 / best;
  p.parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
  p.parm.capture.timeperframe = {1, best};
  return 0;
}

int getRate(const FakeCamera& c, v4l2_streamparm& p) {
  p.parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
  p.parm.capture.timeperframe = {1, static_cast<std::uint32_t>(std::llround(1e9 / static_cast<double>(c.periodNs)))};
  return 0;
}

int queryControl(const FakeCamera& c, v4l2_queryctrl& q) {
  auto it = c.controls.find(q.id);
  if (it == c.controls.end()) return setErrno(EINVAL);
  const FakeControl& k = it->second;
  q.type = k.type, q.minimum = k.minimum, q.maximum = k.maximum, q.step = k.step, q.default_value = k.defaultValue;
  q.flags = 0;
  return 0;
}

// uvc_ctrl_is_accessible: a slave of an auto control is writable only when the master is
// manual, looking first at the request (its last occurrence), then at the current value.
bool accessible(const FakeCamera& c, const v4l2_ext_control* req, std::uint32_t count, std::uint32_t id) {
  const FakeControl& k = c.controls.at(id);
  if (k.master == 0) return true;
  for (std::uint32_t i = count; i-- > 0;)
    if (req[i].id == k.master) return req[i].value == k.masterManual;
  return c.control(k.master) == k.masterManual;
}

// uvc_ctrl_set: clamped to the range, rounded to the step.
void store(FakeControl& k, std::int32_t value) {
  if (k.type == V4L2_CTRL_TYPE_INTEGER)
    value = k.minimum + static_cast<std::int32_t>(std::lround(static_cast<double>(value - k.minimum) / k.step)) * k.step;
  k.current = std::clamp(value, k.minimum, k.maximum);
}

int setControls(FakeCamera& c, v4l2_ext_controls& s) {
  for (std::uint32_t i = 0; i < s.count; ++i) {
    if (!c.controls.count(s.controls[i].id)) return s.error_idx = s.count, setErrno(EINVAL);
    if (!accessible(c, s.controls, s.count, s.controls[i].id)) return s.error_idx = s.count, setErrno(EACCES);
  }
  for (std::uint32_t i = 0; i < s.count; ++i) store(c.controls.at(s.controls[i].id), s.controls[i].value);
  return 0;
}

int getControls(const FakeCamera& c, v4l2_ext_controls& g) {
  for (std::uint32_t i = 0; i < g.count; ++i) {
    if (!c.controls.count(g.controls[i].id)) return g.error_idx = i, setErrno(EINVAL);
    g.controls[i].value = c.control(g.controls[i].id);
  }
  return 0;
}

int dequeue(FakeCamera& c, v4l2_buffer& b) {
  if (c.queued.empty()) return setErrno(EAGAIN);
  b.index = static_cast<std::uint32_t>(c.queued.front());
  c.queued.pop_front();
  auto& px = c.buffers[b.index];
  for (std::size_t i = 0; i < px.size(); i += 2) px[i] = 120, px[i + 1] = 128;  // grey: Y 120, U = V = 128
  const TimestampNs t = static_cast<TimestampNs>(c.sequence) * c.periodNs + c.offsetNs;
  b.timestamp = {static_cast<time_t>(t / 1'000'000'000), static_cast<suseconds_t>(t % 1'000'000'000 / 1000)};
  b.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  if (c.errorSequences.count(c.sequence)) b.flags |= V4L2_BUF_FLAG_ERROR;
  b.bytesused = static_cast<std::uint32_t>(px.size());
  b.sequence = c.sequence++;
  return 0;
}

int queryCap(const FakeCamera& c, int fd, v4l2_capability& cap) {
  const std::uint32_t caps = (c.metadata ? V4L2_CAP_META_CAPTURE : V4L2_CAP_VIDEO_CAPTURE) | V4L2_CAP_STREAMING;
  cap.capabilities = caps | V4L2_CAP_DEVICE_CAPS;
  cap.device_caps = caps;
  std::snprintf(reinterpret_cast<char*>(cap.driver), sizeof cap.driver, "uvcvideo");
  std::snprintf(reinterpret_cast<char*>(cap.card), sizeof cap.card, "HMD Camera %d", fd);
  std::snprintf(reinterpret_cast<char*>(cap.bus_info), sizeof cap.bus_info, "usb-0000:00:14.0-%d", fd - 9);
  return 0;
}

int buffers(FakeCamera& c, unsigned long req, void* arg) {
  if (req == VIDIOC_REQBUFS) {
    auto* r = static_cast<v4l2_requestbuffers*>(arg);
    c.buffers.assign(r->count, std::vector<std::uint8_t>(static_cast<std::size_t>(c.width * c.height * 2)));
    return 0;
  }
  auto* b = static_cast<v4l2_buffer*>(arg);
  if (req == VIDIOC_QBUF) return c.queued.push_back(static_cast<int>(b->index)), 0;
  if (req == VIDIOC_DQBUF) return dequeue(c, *b);
  b->length = static_cast<std::uint32_t>(c.buffers[b->index].size());  // QUERYBUF
  b->m.offset = b->index * b->length;
  return 0;
}

}  // namespace

int enumerate(unsigned long req, void* arg) {
  switch (req) {
    case VIDIOC_ENUM_FMT: {
      auto* d = static_cast<v4l2_fmtdesc*>(arg);
      if (d->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || d->index > 1) return setErrno(EINVAL);
      d->pixelformat = d->index == 0 ? V4L2_PIX_FMT_YUYV : V4L2_PIX_FMT_MJPEG;
      d->flags = d->index == 0 ? 0 : V4L2_FMT_FLAG_COMPRESSED;
      std::snprintf(reinterpret_cast<char*>(d->description), sizeof d->description, "%s",
                    d->index == 0 ? "YUYV 4:2:2" : "Motion-JPEG");
      return 0;
    }
    case VIDIOC_ENUM_FRAMESIZES: {
      auto* f = static_cast<v4l2_frmsizeenum*>(arg);
      if (f->pixel_format == V4L2_PIX_FMT_MJPEG && f->index == 0) {
        f->type = V4L2_FRMSIZE_TYPE_STEPWISE;
        f->stepwise = {160, 1920, 16, 120, 1080, 8};
        return 0;
      }
      if (f->pixel_format != V4L2_PIX_FMT_YUYV || f->index > 1) return setErrno(EINVAL);
      f->type = V4L2_FRMSIZE_TYPE_DISCRETE;
      f->discrete = f->index == 0 ? v4l2_frmsize_discrete{800, 600} : v4l2_frmsize_discrete{640, 480};
      return 0;
    }
    case VIDIOC_ENUM_FRAMEINTERVALS: {
      auto* i = static_cast<v4l2_frmivalenum*>(arg);
      if (i->width == 800 && i->index < 2) {
        i->type = V4L2_FRMIVAL_TYPE_DISCRETE;
        i->discrete = {1, i->index == 0 ? 30u : 15u};
        return 0;
      }
      if (i->width != 640 || i->index > 0) return setErrno(EINVAL);
      i->type = V4L2_FRMIVAL_TYPE_CONTINUOUS;
      i->stepwise = {{1, 60}, {1, 5}, {1, 1}};
      return 0;
    }
    default: return setErrno(EINVAL);
  }
}

int FakeV4l2::open(const char* path) {
  if (auto d = denied.find(path); d != denied.end()) return setErrno(d->second);
  auto it = paths.find(path);
  if (it == paths.end()) return setErrno(ENOENT);
  FakeCamera& c = cams[it->second];
  ++c.opens;
  if (c.unplugged) return setErrno(ENOENT);  // its node is gone until it is plugged back
  c.queued.clear();
  c.streaming = false;
  return it->second;
}

void* FakeV4l2::mmap(std::size_t length, int fd, off_t offset) {
  FakeCamera& c = cams.at(fd);
  const std::size_t index = static_cast<std::size_t>(offset) / length;
  return index < c.buffers.size() ? c.buffers[index].data() : MAP_FAILED;
}

// Frames arrive in (virtual) real time: frame n is there from n * period + offset on, so an
// eye that is ahead waits for its next frame while the other catches up, as with two real
// cameras; a poll that waits for nothing advances the clock by its timeout.
int FakeV4l2::poll(int fd, int timeoutMs) {
  const FakeCamera& c = cams.at(fd);
  if (c.unplugged) return 1;
  const TimestampNs timeout = static_cast<TimestampNs>(timeoutMs) * 1'000'000;
  const TimestampNs next = static_cast<TimestampNs>(c.sequence) * c.periodNs + c.offsetNs;
  if (c.streaming && !c.queued.empty() && next <= now + timeout) {
    now = std::max(now, next);
    return 1;
  }
  now += timeout;
  return 0;
}

int FakeV4l2::ioctl(int fd, unsigned long req, void* arg) {
  FakeCamera& c = cams.at(fd);
  c.ioctls.push_back(static_cast<std::uint32_t>(req));
  if (c.unplugged) return setErrno(ENODEV);
  switch (req) {
    case VIDIOC_QUERYCAP: return queryCap(c, fd, *static_cast<v4l2_capability*>(arg));
    case VIDIOC_ENUM_FMT:
      if (c.metadata) return setErrno(EINVAL);
      [[fallthrough]];
    case VIDIOC_ENUM_FRAMESIZES:
    case VIDIOC_ENUM_FRAMEINTERVALS: return enumerate(req, arg);
    case VIDIOC_S_FMT: return setFormat(c, *static_cast<v4l2_format*>(arg));
    case VIDIOC_S_PARM: return setRate(c, *static_cast<v4l2_streamparm*>(arg));
    case VIDIOC_G_PARM: return getRate(c, *static_cast<v4l2_streamparm*>(arg));
    case VIDIOC_QUERYCTRL: return queryControl(c, *static_cast<v4l2_queryctrl*>(arg));
    case VIDIOC_G_CTRL: {
      auto* ctl = static_cast<v4l2_control*>(arg);
      if (!c.controls.count(ctl->id)) return setErrno(EINVAL);
      return ctl->value = c.control(ctl->id), 0;
    }
    case VIDIOC_S_CTRL: {  // one control: the same access rule, the master at its current value
      auto* ctl = static_cast<v4l2_control*>(arg);
      v4l2_ext_control one{};
      one.id = ctl->id, one.value = ctl->value;
      v4l2_ext_controls s{};
      s.count = 1, s.controls = &one;
      return setControls(c, s);
    }
    case VIDIOC_S_EXT_CTRLS: return setControls(c, *static_cast<v4l2_ext_controls*>(arg));
    case VIDIOC_G_EXT_CTRLS: return getControls(c, *static_cast<v4l2_ext_controls*>(arg));
    case VIDIOC_REQBUFS:
    case VIDIOC_QUERYBUF:
    case VIDIOC_QBUF:
    case VIDIOC_DQBUF: return buffers(c, req, arg);
    case VIDIOC_STREAMON:
      if (c.bandwidthShort) return setErrno(EIO);
      return c.streaming = true, 0;
    case VIDIOC_STREAMOFF: return c.streaming = false, 0;
    default: return setErrno(EINVAL);
  }
}

}  // namespace imp::fake
