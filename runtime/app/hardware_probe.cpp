#include "runtime/app/hardware_probe.hpp"

#include <cstdio>

namespace imp::app {
namespace {

std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

std::string hex4(int v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%04x", v);
  return b;
}

template <class T>
std::string header(const char* title, const ProbeSection<T>& s, const char* driver) {
  std::string out = title;
  if (!s.built) return out.append(": not probed (this imp was built without the ").append(driver).append(" driver)\n");
  if (!s.error.empty()) return out.append(": ").append(s.error).append("\n");
  if (s.found.empty()) return out.append(": none plugged in\n");
  return out.append(":\n");
}

// --- text -------------------------------------------------------------------------

std::string sizeText(const drivers::VideoFrameSize& z) {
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

void videoNodeText(const drivers::VideoDeviceInfo& d, std::string& out) {
  out.append("    ").append(d.path).append("  ").append(d.kind);
  out.append(d.capture ? "" : " (not a camera the v4l2 backend opens)").append("\n");
  for (const std::string& link : d.links) out.append("      ").append(link).append("\n");
  for (const drivers::VideoFormat& f : d.formats) {
    out.append("      ").append(f.fourcc).append("  ").append(f.description).append(f.compressed ? " (compressed)" : "").append("\n");
    for (const drivers::VideoFrameSize& z : f.sizes) out.append("        ").append(sizeText(z)).append("\n");
  }
  for (const drivers::VideoControl& c : d.controls) {
    out.append("      controls.").append(c.key).append(": ").append(std::to_string(c.current));
    out.append(" (").append(std::to_string(c.minimum)).append("..").append(std::to_string(c.maximum));
    out.append(c.unit.empty() ? "" : " " + c.unit).append(", default ").append(std::to_string(c.defaultValue));
    out.append(c.autoMode.empty() ? ")" : "; auto " + c.autoMode + ")").append("\n");
  }
}

// Grouped by camera (card and bus), as v4l2-ctl --list-devices does: UVC gives each camera
// a capture node and a metadata node.
void videoText(const ProbeSection<drivers::VideoDeviceInfo>& s, std::string& out) {
  out.append(header("Video devices (V4L2)", s, "v4l2"));
  const drivers::VideoDeviceInfo* group = nullptr;
  for (const drivers::VideoDeviceInfo& d : s.found) {
    if (!d.error.empty()) {
      out.append("  ").append(d.path).append(": ").append(d.error).append("\n");
      group = nullptr;
      continue;
    }
    if (group == nullptr || d.card != group->card || d.bus != group->bus)
      out.append("  ").append(d.card).append(" (").append(d.bus).append("), ").append(d.driver).append(":\n");
    group = &d;
    videoNodeText(d, out);
  }
}

void hidText(const ProbeSection<drivers::HidDeviceInfo>& s, std::string& out) {
  out.append(header("HID devices (hidapi)", s, "hidapi"));
  for (const drivers::HidDeviceInfo& d : s.found) {
    out.append("  ").append(drivers::hexUsbId(d.vendorId, d.productId)).append("  ").append(d.manufacturer);
    out.append(d.manufacturer.empty() ? "" : " ").append(d.product);
    if (!d.serial.empty()) out.append("  serial ").append(d.serial);
    out.append("\n    ").append(d.path);
    for (auto [page, usage] : d.usages) out.append("  usage ").append(hex4(page)).append(":").append(hex4(usage));
    if (d.interfaceNumber >= 0) out.append("  interface ").append(std::to_string(d.interfaceNumber));
    if (!d.bus.empty()) out.append("  ").append(d.bus);
    out.append("\n");
  }
}

void gpioText(const ProbeSection<drivers::GpioChipInfo>& s, std::string& out) {
  out.append(header("GPIO chips (libgpiod)", s, "gpiod"));
  for (const drivers::GpioChipInfo& c : s.found) {
    out.append("  ").append(c.name);
    if (!c.error.empty()) {
      out.append(": ").append(c.error).append("\n");
      continue;
    }
    out.append("  [").append(c.label).append("]  ").append(std::to_string(c.lineCount)).append(" lines\n");
    for (const drivers::GpioLineInfo& l : c.lines) {  // the ones worth a look: named or taken
      if (l.name.empty() && !l.used) continue;
      out.append("    line ").append(std::to_string(l.offset));
      if (!l.name.empty()) out.append("  \"").append(l.name).append("\"");
      if (l.used) out.append("  used by \"").append(l.consumer).append("\"");
      out.append(l.output ? "  output" : "  input").append(l.activeLow ? "  active-low" : "").append("\n");
    }
  }
}

// --- JSON -------------------------------------------------------------------------

using json::Json;

template <class T, class F>
Json array(const std::vector<T>& items, F&& each) {
  Json out = Json::array();
  for (const T& item : items) out.push_back(each(item));
  return out;
}

template <class T, class F>
Json sectionJson(const ProbeSection<T>& s, const char* key, F&& each) {
  Json out = {{"built", s.built}};
  if (!s.error.empty()) out["error"] = s.error;
  if (s.built && s.error.empty()) out[key] = array(s.found, each);
  return out;
}

// Six digits, as the text shows them: V4L2 gives intervals like 1001/30000 s.
Json rate(double fps) { return json::significant(fps, 6); }

Json sizeJson(const drivers::VideoFrameSize& z) {
  Json out = {{"width", z.width}, {"height", z.height}};
  if (!z.discrete()) {
    out["max_width"] = z.maxWidth;
    out["max_height"] = z.maxHeight;
    out["step_width"] = z.stepWidth;
    out["step_height"] = z.stepHeight;
  }
  out["fps"] = array(z.fps, rate);
  if (z.maxFps > 0) {
    out["min_fps"] = rate(z.minFps);
    out["max_fps"] = rate(z.maxFps);
  }
  return out;
}

Json videoFormatJson(const drivers::VideoFormat& f) {
  return {{"fourcc", f.fourcc}, {"description", f.description}, {"compressed", f.compressed},
          {"sizes", array(f.sizes, sizeJson)}};
}

Json videoControlJson(const drivers::VideoControl& c) {
  Json out = {{"key", c.key}, {"unit", c.unit}, {"min", c.minimum}, {"max", c.maximum}, {"step", c.step},
              {"default", c.defaultValue}, {"current", c.current}};
  if (!c.autoMode.empty()) out["auto"] = c.autoMode == "on";
  return out;
}

Json videoJson(const drivers::VideoDeviceInfo& d) {
  Json out = {{"path", d.path}, {"links", d.links}};
  if (!d.error.empty()) {
    out["error"] = d.error;
    return out;
  }
  out.update({{"driver", d.driver}, {"card", d.card}, {"bus", d.bus}, {"kind", d.kind}, {"capture", d.capture},
              {"formats", array(d.formats, videoFormatJson)}, {"controls", array(d.controls, videoControlJson)}});
  return out;
}

Json hidJson(const drivers::HidDeviceInfo& d) {
  return {{"path", d.path},
          {"id", drivers::hexUsbId(d.vendorId, d.productId)},
          {"manufacturer", d.manufacturer},
          {"product", d.product},
          {"serial", d.serial},
          {"interface", d.interfaceNumber},
          {"bus", d.bus},
          {"usages", array(d.usages, [](const std::pair<int, int>& u) -> Json {
             return {{"usage_page", u.first}, {"usage", u.second}};
           })}};
}

Json gpioJson(const drivers::GpioChipInfo& c) {
  Json out = {{"name", c.name}};
  if (!c.error.empty()) {
    out["error"] = c.error;
    return out;
  }
  out["label"] = c.label;
  out["lines"] = c.lineCount;
  out["line_info"] = array(c.lines, [](const drivers::GpioLineInfo& l) -> Json {
    return {{"offset", l.offset}, {"name", l.name},     {"consumer", l.consumer},
            {"used", l.used},     {"output", l.output}, {"active_low", l.activeLow}};
  });
  return out;
}

}  // namespace

HardwareProbe probeHardware() {
  HardwareProbe p;
#ifdef IMP_HAVE_DRIVER_V4L2
  p.video.built = true;
  p.video.found = drivers::probeVideoDevices(*drivers::systemV4l2Io());
#endif
#ifdef IMP_HAVE_DRIVER_HIDAPI
  p.hid.built = true;
  if (auto hid = drivers::probeHidDevices(); hid)
    p.hid.found = std::move(*hid);
  else
    p.hid.error = hid.error().message;
#endif
#ifdef IMP_HAVE_DRIVER_GPIOD
  p.gpio.built = true;
  p.gpio.found = drivers::probeGpioChips(*drivers::libgpiodChips());
#endif
  return p;
}

std::string probeText(const HardwareProbe& probe) {
  std::string out;
  videoText(probe.video, out);
  hidText(probe.hid, out);
  gpioText(probe.gpio, out);
  return out;
}

json::Json probeJson(const HardwareProbe& probe) {
  return {{"video", sectionJson(probe.video, "devices", videoJson)},
          {"hid", sectionJson(probe.hid, "devices", hidJson)},
          {"gpio", sectionJson(probe.gpio, "chips", gpioJson)}};
}

}  // namespace imp::app
