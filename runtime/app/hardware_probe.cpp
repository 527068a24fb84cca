#include "runtime/app/hardware_probe.hpp"

#include <cstdio>

#include "runtime/core/json_object.hpp"

namespace imp::app {
namespace {

using json::quote;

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

template <class T, class F>
std::string array(const std::vector<T>& items, F&& each) {
  std::string out = "[";
  for (const T& item : items) out.append(out.size() > 1 ? ", " : "").append(each(item));
  return out.append("]");
}

template <class T, class F>
std::string sectionJson(const ProbeSection<T>& s, const char* key, F&& each) {
  std::string out = std::string("{\"built\": ") + (s.built ? "true" : "false");
  if (!s.error.empty()) out.append(", \"error\": ").append(quote(s.error));
  if (s.built && s.error.empty()) out.append(", \"").append(key).append("\": ").append(array(s.found, each));
  return out.append("}");
}

std::string sizeJson(const drivers::VideoFrameSize& z) {
  std::string out = "{\"width\": " + std::to_string(z.width) + ", \"height\": " + std::to_string(z.height);
  if (!z.discrete())
    out.append(", \"max_width\": ").append(std::to_string(z.maxWidth)).append(", \"max_height\": ")
        .append(std::to_string(z.maxHeight)).append(", \"step_width\": ").append(std::to_string(z.stepWidth))
        .append(", \"step_height\": ").append(std::to_string(z.stepHeight));
  out.append(", \"fps\": ").append(array(z.fps, number));
  if (z.maxFps > 0) out.append(", \"min_fps\": ").append(number(z.minFps)).append(", \"max_fps\": ").append(number(z.maxFps));
  return out.append("}");
}

std::string videoJson(const drivers::VideoDeviceInfo& d) {
  std::string out = "{\"path\": " + quote(d.path) + ", \"links\": " + array(d.links, [](const std::string& l) { return quote(l); });
  if (!d.error.empty()) return out.append(", \"error\": ").append(quote(d.error)).append("}");
  out.append(", \"driver\": ").append(quote(d.driver)).append(", \"card\": ").append(quote(d.card));
  out.append(", \"bus\": ").append(quote(d.bus)).append(", \"kind\": ").append(quote(d.kind));
  out.append(", \"capture\": ").append(d.capture ? "true" : "false").append(", \"formats\": ");
  out.append(array(d.formats, [](const drivers::VideoFormat& f) {
    return "{\"fourcc\": " + quote(f.fourcc) + ", \"description\": " + quote(f.description) +
           ", \"compressed\": " + (f.compressed ? "true" : "false") + ", \"sizes\": " + array(f.sizes, sizeJson) + "}";
  }));
  return out.append("}");
}

std::string hidJson(const drivers::HidDeviceInfo& d) {
  std::string out = "{\"path\": " + quote(d.path) + ", \"id\": " + quote(drivers::hexUsbId(d.vendorId, d.productId));
  out.append(", \"manufacturer\": ").append(quote(d.manufacturer)).append(", \"product\": ").append(quote(d.product));
  out.append(", \"serial\": ").append(quote(d.serial)).append(", \"interface\": ").append(std::to_string(d.interfaceNumber));
  out.append(", \"bus\": ").append(quote(d.bus)).append(", \"usages\": ");
  out.append(array(d.usages, [](const std::pair<int, int>& u) {
    return "{\"usage_page\": " + std::to_string(u.first) + ", \"usage\": " + std::to_string(u.second) + "}";
  }));
  return out.append("}");
}

std::string gpioJson(const drivers::GpioChipInfo& c) {
  std::string out = "{\"name\": " + quote(c.name);
  if (!c.error.empty()) return out.append(", \"error\": ").append(quote(c.error)).append("}");
  out.append(", \"label\": ").append(quote(c.label)).append(", \"lines\": ").append(std::to_string(c.lineCount));
  out.append(", \"line_info\": ").append(array(c.lines, [](const drivers::GpioLineInfo& l) {
    return "{\"offset\": " + std::to_string(l.offset) + ", \"name\": " + quote(l.name) + ", \"consumer\": " +
           quote(l.consumer) + ", \"used\": " + (l.used ? "true" : "false") + ", \"output\": " +
           (l.output ? "true" : "false") + ", \"active_low\": " + (l.activeLow ? "true" : "false") + "}";
  }));
  return out.append("}");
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

std::string probeJson(const HardwareProbe& probe) {
  return "{\"video\": " + sectionJson(probe.video, "devices", videoJson) + ", \"hid\": " +
         sectionJson(probe.hid, "devices", hidJson) + ", \"gpio\": " + sectionJson(probe.gpio, "chips", gpioJson) + "}";
}

}  // namespace imp::app
