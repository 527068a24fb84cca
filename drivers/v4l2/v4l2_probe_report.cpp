// `imp devices`' lines and JSON for the video nodes probeVideoDevices found.
#include <cstdio>

#include "drivers/v4l2/v4l2_probe.hpp"

namespace imp::drivers {
namespace {

std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

std::string sizeText(const VideoFrameSize& z) {
  std::string s = std::to_string(z.width) + "x" + std::to_string(z.height);
  if (!z.discrete())
    s.append(" - ").append(std::to_string(z.maxWidth)).append("x").append(std::to_string(z.maxHeight))
        .append(" step ").append(std::to_string(z.stepWidth)).append("x").append(std::to_string(z.stepHeight));
  std::string rates;
  for (double f : z.fps) rates.append(rates.empty() ? "" : ", ").append(number(f));
  if (z.maxFps > 0) rates = number(z.minFps) + "-" + number(z.maxFps);
  if (!rates.empty()) s.append("  ").append(rates).append(" fps");
  return s;
}

void controlText(const VideoControl& c, std::string& out) {
  out.append("      controls.").append(c.key).append(": ").append(std::to_string(c.current));
  out.append(" (").append(std::to_string(c.minimum)).append("..").append(std::to_string(c.maximum));
  out.append(c.unit.empty() ? "" : " " + c.unit).append(", default ").append(std::to_string(c.defaultValue));
  out.append(c.autoMode.empty() ? ")" : "; auto " + c.autoMode + ")").append("\n");
}

void nodeText(const VideoDeviceInfo& d, std::string& out) {
  out.append("    ").append(d.path).append("  ").append(d.kind);
  out.append(d.capture ? "" : " (not a camera the v4l2 backend opens)").append("\n");
  for (const std::string& link : d.links) out.append("      ").append(link).append("\n");
  for (const VideoFormat& f : d.formats) {
    out.append("      ").append(f.fourcc).append("  ").append(f.description).append(f.compressed ? " (compressed)" : "").append("\n");
    for (const VideoFrameSize& z : f.sizes) out.append("        ").append(sizeText(z)).append("\n");
  }
  for (const VideoControl& c : d.controls) controlText(c, out);
}

using json::Json;

// Six digits, as the text shows them: V4L2 gives intervals like 1001/30000 s.
Json rate(double fps) { return json::significant(fps, 6); }

Json sizeJson(const VideoFrameSize& z) {
  Json out = {{"width", z.width}, {"height", z.height}};
  if (!z.discrete()) {
    out["max_width"] = z.maxWidth;
    out["max_height"] = z.maxHeight;
    out["step_width"] = z.stepWidth;
    out["step_height"] = z.stepHeight;
  }
  out["fps"] = Json::array();
  for (double f : z.fps) out["fps"].push_back(rate(f));
  if (z.maxFps > 0) {
    out["min_fps"] = rate(z.minFps);
    out["max_fps"] = rate(z.maxFps);
  }
  return out;
}

Json formatJson(const VideoFormat& f) {
  Json sizes = Json::array();
  for (const VideoFrameSize& z : f.sizes) sizes.push_back(sizeJson(z));
  return {{"fourcc", f.fourcc}, {"description", f.description}, {"compressed", f.compressed}, {"sizes", sizes}};
}

Json controlJson(const VideoControl& c) {
  Json out = {{"key", c.key}, {"unit", c.unit}, {"min", c.minimum}, {"max", c.maximum}, {"step", c.step},
              {"default", c.defaultValue}, {"current", c.current}};
  if (!c.autoMode.empty()) out["auto"] = c.autoMode == "on";
  return out;
}

}  // namespace

// Grouped by camera (card and bus), as v4l2-ctl --list-devices does: UVC gives each camera
// a capture node and a metadata node.
std::string videoDevicesText(const std::vector<VideoDeviceInfo>& found) {
  std::string out;
  const VideoDeviceInfo* group = nullptr;
  for (const VideoDeviceInfo& d : found) {
    if (!d.error.empty()) {
      out.append("  ").append(d.path).append(": ").append(d.error).append("\n");
      group = nullptr;
      continue;
    }
    if (group == nullptr || d.card != group->card || d.bus != group->bus)
      out.append("  ").append(d.card).append(" (").append(d.bus).append("), ").append(d.driver).append(":\n");
    group = &d;
    nodeText(d, out);
  }
  return out;
}

json::Json videoDeviceJson(const VideoDeviceInfo& d) {
  Json out = {{"path", d.path}, {"links", d.links}};
  if (!d.error.empty()) {
    out["error"] = d.error;
    return out;
  }
  Json formats = Json::array(), controls = Json::array();
  for (const VideoFormat& f : d.formats) formats.push_back(formatJson(f));
  for (const VideoControl& c : d.controls) controls.push_back(controlJson(c));
  out.update({{"driver", d.driver}, {"card", d.card}, {"bus", d.bus}, {"kind", d.kind}, {"capture", d.capture},
              {"formats", formats}, {"controls", controls}});
  return out;
}

}  // namespace imp::drivers
