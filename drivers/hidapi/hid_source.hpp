#pragma once
// The seam between the HID switch/knob logic and hidapi: a device that yields input
// reports and reconnects by itself after an unplug. hidapi_source.cpp is the real
// one; tests use a fake.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "hal/result.hpp"

namespace imp::drivers {

struct HidSpec {
  std::uint16_t vendorId = 0, productId = 0;
  std::string serial;  // empty: the first matching device
  int usagePage = -1, usage = -1;
};

struct HidInputReport {
  TimestampNs timestamp = 0;  // when it was read (hidraw gives no device time)
  std::vector<std::uint8_t> bytes;
};

class HidSource {
 public:
  virtual ~HidSource() = default;
  // Appends the waiting reports without blocking. Disconnected while unplugged; it
  // tries to reopen the device on later calls.
  virtual Result<std::size_t> read(std::vector<HidInputReport>& out) = 0;
  virtual std::string describe() const = 0;
};

Result<std::unique_ptr<HidSource>> openHidapiSource(const HidSpec& spec);

}  // namespace imp::drivers
