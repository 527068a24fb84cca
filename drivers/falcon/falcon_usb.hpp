#pragma once
// The seam between the Falcon driver and libusb: the four USB calls the protocol
// needs (FTDI vendor control requests, bulk out 0x02, bulk in 0x81). libusb_usb.cpp
// is the real one; tests feed synthesized bytes through a fake, so the packet,
// firmware and disconnect logic runs without a device.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::drivers::falcon {

constexpr std::uint16_t kVendorId = 0x0403;   // FTDI
constexpr std::uint16_t kProductId = 0xcb48;  // Novint Falcon's FT232

class FalconUsb {
 public:
  virtual ~FalconUsb() = default;
  // An FTDI vendor request (bmRequestType 0x40, no data stage).
  virtual Status control(std::uint8_t request, std::uint16_t value) = 0;
  virtual Status write(std::span<const std::uint8_t> bytes) = 0;
  // One bulk-in transfer: what the FT232 sends, its 2 modem-status bytes first.
  // Disconnected once the device is gone.
  virtual Result<std::size_t> read(std::span<std::uint8_t> into, int timeoutMs) = 0;
  virtual std::string describe() const = 0;
};

// The `index`-th Falcon on the bus (0: the first), interface 0 claimed.
Result<std::unique_ptr<FalconUsb>> openLibusbFalcon(int index);

}  // namespace imp::drivers::falcon
