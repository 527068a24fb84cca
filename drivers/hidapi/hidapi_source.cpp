// The only code that includes hidapi.
#include <hidapi/hidapi.h>

#include <cwchar>

#include "drivers/hidapi/hid_probe.hpp"
#include "drivers/hidapi/hid_source.hpp"

namespace imp::drivers {
namespace {

constexpr TimestampNs kReopenEveryNs = 1'000'000'000;

std::string hexId(const HidSpec& s) { return hexUsbId(s.vendorId, s.productId); }

const char* busName(const hid_device_info& d) {
#if HID_API_VERSION >= HID_API_MAKE_VERSION(0, 13, 0)
  switch (d.bus_type) {
    case HID_API_BUS_USB: return "usb";
    case HID_API_BUS_BLUETOOTH: return "bluetooth";
    case HID_API_BUS_I2C: return "i2c";
    case HID_API_BUS_SPI: return "spi";
    default: return "";
  }
#else
  (void)d;
  return "";
#endif
}

std::wstring wide(const wchar_t* s) { return s != nullptr ? std::wstring(s) : std::wstring(); }

bool serialMatches(const wchar_t* serial, const std::string& wanted) {
  if (wanted.empty()) return true;
  if (serial == nullptr) return false;
  std::string s;
  for (const wchar_t* c = serial; *c; ++c) s += static_cast<char>(*c);
  return s == wanted;
}

class HidapiSource final : public HidSource {
 public:
  explicit HidapiSource(HidSpec spec) : spec_(std::move(spec)) {}
  ~HidapiSource() override {
    if (dev_) hid_close(dev_);
  }

  Status open() {
    hid_device_info* list = hid_enumerate(spec_.vendorId, spec_.productId);
    std::string path;
    for (hid_device_info* d = list; d != nullptr && path.empty(); d = d->next)
      if (serialMatches(d->serial_number, spec_.serial) && (spec_.usagePage < 0 || d->usage_page == spec_.usagePage) &&
          (spec_.usage < 0 || d->usage == spec_.usage))
        path = d->path;
    hid_free_enumeration(list);
    if (path.empty()) return fail(ErrorCode::Disconnected, "HID device " + hexId(spec_) + " is not plugged in");
    dev_ = hid_open_path(path.c_str());
    if (dev_ == nullptr) return fail(ErrorCode::Io, "HID device " + hexId(spec_) + " at " + path + ": cannot open (permissions? see systemd/70-imp.rules)");
    hid_set_nonblocking(dev_, 1);
    path_ = path;
    return {};
  }

  Result<std::size_t> read(std::vector<HidInputReport>& out) override {
    if (dev_ == nullptr) {
      const TimestampNs now = monotonicNowNs();
      if (now - lastTry_ < kReopenEveryNs) return fail(ErrorCode::Disconnected, describe() + ": unplugged");
      lastTry_ = now;
      if (auto s = open(); !s) return fail(ErrorCode::Disconnected, s.error().message);
    }
    std::size_t n = 0;
    unsigned char buf[64];
    for (;;) {
      const int got = hid_read(dev_, buf, sizeof buf);
      if (got == 0) break;
      if (got < 0) {  // unplugged: close now, reopen later
        hid_close(dev_);
        dev_ = nullptr;
        lastTry_ = monotonicNowNs();
        return fail(ErrorCode::Disconnected, describe() + ": read failed (unplugged?)");
      }
      out.push_back({monotonicNowNs(), std::vector<std::uint8_t>(buf, buf + got)});
      ++n;
    }
    return n;
  }

  std::string describe() const override { return "HID " + hexId(spec_) + (path_.empty() ? "" : " at " + path_); }

 private:
  HidSpec spec_;
  hid_device* dev_ = nullptr;
  std::string path_;
  TimestampNs lastTry_ = 0;
};

}  // namespace

Result<std::vector<HidEnumEntry>> enumerateHidapi() {
  if (hid_init() != 0) return fail(ErrorCode::Io, "hidapi: hid_init failed");
  std::vector<HidEnumEntry> out;
  hid_device_info* list = hid_enumerate(0, 0);
  for (const hid_device_info* d = list; d != nullptr; d = d->next)
    out.push_back({d->path != nullptr ? d->path : "", d->vendor_id, d->product_id, d->release_number,
                   wide(d->serial_number), wide(d->manufacturer_string), wide(d->product_string), d->usage_page,
                   d->usage, d->interface_number, busName(*d)});
  hid_free_enumeration(list);
  return out;
}

Result<std::unique_ptr<HidSource>> openHidapiSource(const HidSpec& spec) {
  if (hid_init() != 0) return fail(ErrorCode::Io, "hidapi: hid_init failed");
  auto source = std::make_unique<HidapiSource>(spec);
  if (auto s = source->open(); !s) return std::unexpected(s.error());
  return std::unique_ptr<HidSource>(std::move(source));
}

}  // namespace imp::drivers
