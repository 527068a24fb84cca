#include "drivers/v4l2/v4l2_probe.hpp"

#include <linux/videodev2.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "drivers/v4l2/v4l2_controls.hpp"
#include "runtime/core/device_order.hpp"

namespace imp::drivers {
namespace {

// Drivers end every enumeration with EINVAL; a broken one that never does must not hang the probe.
constexpr std::uint32_t kMaxEnumerated = 256;

std::string text(const std::uint8_t* chars, std::size_t max) {
  const char* c = reinterpret_cast<const char*>(chars);
  return std::string(c, strnlen(c, max));
}

std::string fourccText(std::uint32_t f) {
  std::string s;
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((f >> (8 * i)) & 0xff));
  if (f & (1u << 31)) s.back() = static_cast<char>(s.back() & 0x7f), s.append("-BE");  // V4L2_PIX_FMT_FLAG_BE
  return s;
}

std::string kindOf(std::uint32_t caps) {
  if (caps & V4L2_CAP_VIDEO_CAPTURE) return "video capture";
  if (caps & V4L2_CAP_VIDEO_CAPTURE_MPLANE) return "video capture (multi-planar)";
  if (caps & V4L2_CAP_META_CAPTURE) return "metadata capture";  // UVC's second node per camera
  if (caps & (V4L2_CAP_VIDEO_M2M | V4L2_CAP_VIDEO_M2M_MPLANE)) return "memory-to-memory";
  if (caps & (V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_VIDEO_OUTPUT_MPLANE)) return "video output";
  return "other";
}

double fps(const v4l2_fract& interval) {
  return interval.numerator > 0 ? static_cast<double>(interval.denominator) / interval.numerator : 0;
}

void probeRates(V4l2Io& io, int fd, std::uint32_t pixelFormat, VideoFrameSize& size) {
  for (std::uint32_t i = 0; i < kMaxEnumerated; ++i) {
    v4l2_frmivalenum iv{};
    iv.index = i;
    iv.pixel_format = pixelFormat;
    iv.width = size.width;
    iv.height = size.height;
    if (io.ioctl(fd, VIDIOC_ENUM_FRAMEINTERVALS, &iv) != 0) return;
    if (iv.type == V4L2_FRMIVAL_TYPE_DISCRETE) {
      size.fps.push_back(fps(iv.discrete));
      continue;
    }
    // A range: the longest interval is the lowest rate.
    size.minFps = fps(iv.stepwise.max);
    size.maxFps = fps(iv.stepwise.min);
    return;
  }
}

std::vector<VideoFrameSize> probeSizes(V4l2Io& io, int fd, std::uint32_t pixelFormat) {
  std::vector<VideoFrameSize> out;
  for (std::uint32_t i = 0; i < kMaxEnumerated; ++i) {
    v4l2_frmsizeenum fs{};
    fs.index = i;
    fs.pixel_format = pixelFormat;
    if (io.ioctl(fd, VIDIOC_ENUM_FRAMESIZES, &fs) != 0) break;
    VideoFrameSize size;
    if (fs.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
      size.width = fs.discrete.width;
      size.height = fs.discrete.height;
      probeRates(io, fd, pixelFormat, size);
      out.push_back(size);
      continue;
    }
    // Stepwise or continuous: one entry, no rates (they differ per size), as v4l2-ctl does.
    size.width = fs.stepwise.min_width, size.height = fs.stepwise.min_height;
    size.maxWidth = fs.stepwise.max_width, size.maxHeight = fs.stepwise.max_height;
    size.stepWidth = fs.stepwise.step_width, size.stepHeight = fs.stepwise.step_height;
    out.push_back(size);
    break;
  }
  return out;
}

std::vector<VideoFormat> probeFormats(V4l2Io& io, int fd) {
  std::vector<VideoFormat> out;
  for (std::uint32_t i = 0; i < kMaxEnumerated; ++i) {
    v4l2_fmtdesc d{};
    d.index = i;
    d.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (io.ioctl(fd, VIDIOC_ENUM_FMT, &d) != 0) break;
    VideoFormat f;
    f.fourcc = fourccText(d.pixelformat);
    f.description = text(d.description, sizeof d.description);
    f.compressed = (d.flags & V4L2_FMT_FLAG_COMPRESSED) != 0;
    f.sizes = probeSizes(io, fd, d.pixelformat);
    out.push_back(std::move(f));
  }
  return out;
}

std::int32_t currentValue(V4l2Io& io, int fd, std::uint32_t id, std::int32_t fallback) {
  v4l2_control c{id, 0};
  return io.ioctl(fd, VIDIOC_G_CTRL, &c) == 0 ? c.value : fallback;
}

std::vector<VideoControl> probeControls(V4l2Io& io, int fd) {
  std::vector<VideoControl> out;
  for (const ConfigurableControl& k : configurableControls()) {
    v4l2_queryctrl q{};
    q.id = k.id;
    if (io.ioctl(fd, VIDIOC_QUERYCTRL, &q) != 0 || (q.flags & V4L2_CTRL_FLAG_DISABLED)) continue;
    VideoControl c{k.key, k.unit, q.minimum, q.maximum, q.step, q.default_value, 0, ""};
    c.current = currentValue(io, fd, k.id, q.default_value);
    v4l2_queryctrl a{};
    a.id = k.autoId;
    if (k.autoId != 0 && io.ioctl(fd, VIDIOC_QUERYCTRL, &a) == 0)
      c.autoMode = currentValue(io, fd, k.autoId, a.default_value) == k.manual ? "off" : "on";
    out.push_back(c);
  }
  return out;
}

VideoDeviceInfo probeNode(V4l2Io& io, const std::string& path) {
  VideoDeviceInfo info;
  info.path = path;
  const int fd = io.open(path.c_str());
  if (fd < 0) {
    info.error = std::string("cannot open: ") + std::strerror(errno) +
                 (errno == EACCES ? " (not in group video? see systemd/70-imp.rules)" : "");
    return info;
  }
  v4l2_capability caps{};
  if (io.ioctl(fd, VIDIOC_QUERYCAP, &caps) != 0) {
    info.error = std::string("VIDIOC_QUERYCAP: ") + std::strerror(errno) + " (not a V4L2 device?)";
    io.close(fd);
    return info;
  }
  info.driver = text(caps.driver, sizeof caps.driver);
  info.card = text(caps.card, sizeof caps.card);
  info.bus = text(caps.bus_info, sizeof caps.bus_info);
  const std::uint32_t dc = caps.capabilities & V4L2_CAP_DEVICE_CAPS ? caps.device_caps : caps.capabilities;
  info.kind = kindOf(dc);
  info.capture = (dc & V4L2_CAP_VIDEO_CAPTURE) && (dc & V4L2_CAP_STREAMING);
  if (info.capture) info.formats = probeFormats(io, fd), info.controls = probeControls(io, fd);
  io.close(fd);
  return info;
}

}  // namespace

std::vector<VideoDeviceInfo> probeVideoDevices(V4l2Io& io) {
  V4l2Nodes nodes = io.listNodes();
  std::sort(nodes.devices.begin(), nodes.devices.end(), deviceOrderLess);
  std::sort(nodes.links.begin(), nodes.links.end());
  std::vector<VideoDeviceInfo> out;
  for (const std::string& path : nodes.devices) {
    VideoDeviceInfo info = probeNode(io, path);
    for (const auto& [link, target] : nodes.links)
      if (target == path) info.links.push_back(link);
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace imp::drivers
