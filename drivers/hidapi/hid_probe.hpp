#pragma once
// What HID devices are plugged in, for `imp devices`: hid_enumerate(0, 0) behind a
// seam, so that a rig config's vid/pid/serial/usage can be read off. Plain structs: the
// app includes this header without hidapi's.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"

namespace imp::drivers {

// One hid_enumerate() record as hidapi gives it (its strings are wide).
struct HidEnumEntry {
  std::string path;  // /dev/hidrawN
  std::uint16_t vendorId = 0, productId = 0, releaseNumber = 0;
  std::wstring serial, manufacturer, product;
  int usagePage = 0, usage = 0;
  int interfaceNumber = -1;
  std::string bus;  // "usb", "bluetooth", "i2c", "spi", "" when hidapi does not say
};

// One device node: hidapi lists a node once per top-level usage, merged here.
struct HidDeviceInfo {
  std::string path;
  std::uint16_t vendorId = 0, productId = 0, releaseNumber = 0;
  std::string serial, manufacturer, product;  // UTF-8
  std::vector<std::pair<int, int>> usages;    // (usage page, usage)
  int interfaceNumber = -1;
  std::string bus;
};

using HidEnumerator = std::function<Result<std::vector<HidEnumEntry>>()>;

// hid_enumerate(0, 0): every HID device the process may see (hidraw nodes).
Result<std::vector<HidEnumEntry>> enumerateHidapi();

// Merged by path, sorted by VID:PID then path.
Result<std::vector<HidDeviceInfo>> probeHidDevices(const HidEnumerator& enumerate = enumerateHidapi);

// "077d:0410", as lsusb prints it and the rig config takes it.
std::string hexUsbId(std::uint16_t vendorId, std::uint16_t productId);

// `imp devices`' lines for them (hid_probe_report.cpp): id, names, serial, then the node
// with its usages, interface and bus.
std::string hidDevicesText(const std::vector<HidDeviceInfo>& found);
// One device: {"path", "id", "manufacturer", "product", "serial", "interface", "bus", "usages"}.
json::Json hidDeviceJson(const HidDeviceInfo& device);

}  // namespace imp::drivers
