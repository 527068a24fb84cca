#pragma once
// What video devices are plugged in, for `imp devices` (like `v4l2-ctl --list-devices
// --list-formats-ext`): every /dev/video* node with its stable links, what the driver
// says it is, and for capture nodes the formats, frame sizes and rates a rig config can
// ask for. Plain structs: the app includes this header without the V4L2 headers.
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/v4l2/v4l2_io.hpp"
#include "runtime/core/json.hpp"

namespace imp::drivers {

struct VideoFrameSize {
  std::uint32_t width = 0, height = 0;  // the size, or the smallest of a range
  // A stepwise or continuous range (0 for a discrete size): up to max in steps.
  std::uint32_t maxWidth = 0, maxHeight = 0, stepWidth = 0, stepHeight = 0;
  std::vector<double> fps;        // discrete frame rates, as the driver lists them
  double minFps = 0, maxFps = 0;  // a stepwise or continuous interval range instead
  bool discrete() const { return maxWidth == 0; }
};

struct VideoFormat {
  std::string fourcc;       // "YUYV", "MJPG"
  std::string description;  // the driver's words
  bool compressed = false;
  std::vector<VideoFrameSize> sizes;
};

// A control a rig config can set (`controls:` of the v4l2 camera), as VIDIOC_QUERYCTRL and
// VIDIOC_G_CTRL report it; its auto mode's current value where it has one.
struct VideoControl {
  std::string key;   // the rig config's name: exposure, white_balance, gain, saturation
  std::string unit;  // "100 us", "K", or empty for the camera's own units
  std::int32_t minimum = 0, maximum = 0, step = 0, defaultValue = 0, current = 0;
  std::string autoMode;  // "on", "off" or empty (no auto mode)
};

struct VideoDeviceInfo {
  std::string path;                // /dev/videoN
  std::vector<std::string> links;  // /dev/v4l/by-id/..., /dev/v4l/by-path/... that point at it
  std::string driver, card, bus;   // VIDIOC_QUERYCAP
  bool capture = false;            // single-planar streaming capture: what the v4l2 backend opens
  std::string kind;                // "video capture", "metadata capture", "video output", ...
  std::string error;               // why it could not be opened or queried; empty when it was
  std::vector<VideoFormat> formats;
  std::vector<VideoControl> controls;
};

// Opens each node read-only in effect (no format is set, nothing streams), in the
// nodes' numeric order. A node that cannot be opened is listed with its error.
std::vector<VideoDeviceInfo> probeVideoDevices(V4l2Io& io);

// `imp devices`' lines for them (v4l2_probe_report.cpp): grouped per camera like v4l2-ctl,
// each node with its links, formats, sizes, rates and controls.
std::string videoDevicesText(const std::vector<VideoDeviceInfo>& found);
// One node: {"path", "links", "driver", "card", "bus", "kind", "capture", "formats", "controls"}.
json::Json videoDeviceJson(const VideoDeviceInfo& device);

}  // namespace imp::drivers
