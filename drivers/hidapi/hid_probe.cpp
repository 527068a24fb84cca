#include "drivers/hidapi/hid_probe.hpp"

#include <algorithm>
#include <cstdio>
#include <tuple>

namespace imp::drivers {
namespace {

// wchar_t is UTF-32 on Linux; device strings are printed and written as JSON in UTF-8.
std::string utf8(const std::wstring& w) {
  std::string out;
  for (wchar_t wc : w) {
    auto c = static_cast<std::uint32_t>(wc);
    if (c > 0x10ffff || (c >= 0xd800 && c <= 0xdfff)) c = 0xfffd;  // not a character: the replacement one
    if (c < 0x80) {
      out.push_back(static_cast<char>(c));
    } else if (c < 0x800) {
      out.push_back(static_cast<char>(0xc0 | (c >> 6)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3f)));
    } else if (c < 0x10000) {
      out.push_back(static_cast<char>(0xe0 | (c >> 12)));
      out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3f)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3f)));
    } else {
      out.push_back(static_cast<char>(0xf0 | (c >> 18)));
      out.push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3f)));
      out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3f)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3f)));
    }
  }
  return out;
}

HidDeviceInfo fromEntry(const HidEnumEntry& e) {
  HidDeviceInfo d;
  d.path = e.path;
  d.vendorId = e.vendorId, d.productId = e.productId, d.releaseNumber = e.releaseNumber;
  d.serial = utf8(e.serial), d.manufacturer = utf8(e.manufacturer), d.product = utf8(e.product);
  d.interfaceNumber = e.interfaceNumber;
  d.bus = e.bus;
  return d;
}

}  // namespace

std::string hexUsbId(std::uint16_t vendorId, std::uint16_t productId) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04x:%04x", vendorId, productId);
  return buf;
}

Result<std::vector<HidDeviceInfo>> probeHidDevices(const HidEnumerator& enumerate) {
  auto entries = enumerate();
  if (!entries) return std::unexpected(entries.error());
  std::vector<HidDeviceInfo> out;
  for (const HidEnumEntry& e : *entries) {
    auto same = std::find_if(out.begin(), out.end(), [&](const HidDeviceInfo& d) { return d.path == e.path; });
    if (same == out.end()) same = out.insert(out.end(), fromEntry(e));
    const std::pair usage{e.usagePage, e.usage};
    if (std::find(same->usages.begin(), same->usages.end(), usage) == same->usages.end()) same->usages.push_back(usage);
  }
  std::sort(out.begin(), out.end(), [](const HidDeviceInfo& a, const HidDeviceInfo& b) {
    return std::tie(a.vendorId, a.productId, a.path) < std::tie(b.vendorId, b.productId, b.path);
  });
  return out;
}

}  // namespace imp::drivers
