// `imp devices`' lines and JSON for the HID devices probeHidDevices found.
#include <cstdio>

#include "drivers/hidapi/hid_probe.hpp"

namespace imp::drivers {

std::string hidDevicesText(const std::vector<HidDeviceInfo>& found) {
  std::string out;
  for (const HidDeviceInfo& d : found) {
    out.append("  ").append(hexUsbId(d.vendorId, d.productId)).append("  ").append(d.manufacturer);
    out.append(d.manufacturer.empty() ? "" : " ").append(d.product);
    if (!d.serial.empty()) out.append("  serial ").append(d.serial);
    out.append("\n    ").append(d.path);
    for (auto [page, usage] : d.usages) {
      char text[40];
      std::snprintf(text, sizeof text, "  usage 0x%04x:0x%04x", page, usage);
      out.append(text);
    }
    if (d.interfaceNumber >= 0) out.append("  interface ").append(std::to_string(d.interfaceNumber));
    if (!d.bus.empty()) out.append("  ").append(d.bus);
    out.append("\n");
  }
  return out;
}

json::Json hidDeviceJson(const HidDeviceInfo& d) {
  json::Json usages = json::Json::array();
  for (auto [page, usage] : d.usages) usages.push_back({{"usage_page", page}, {"usage", usage}});
  return {{"path", d.path},       {"id", hexUsbId(d.vendorId, d.productId)}, {"manufacturer", d.manufacturer},
          {"product", d.product}, {"serial", d.serial},                        {"interface", d.interfaceNumber},
          {"bus", d.bus},         {"usages", usages}};
}

}  // namespace imp::drivers
