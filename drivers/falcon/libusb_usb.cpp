// The real FalconUsb: libusb-1.0, synchronous transfers (one exchange per servo tick
// needs no event thread).
#include <libusb.h>

#include "drivers/falcon/falcon_usb.hpp"

namespace imp::drivers::falcon {
namespace {

constexpr unsigned char kOut = 0x02, kIn = 0x81;
constexpr unsigned kControlTimeoutMs = 1000;

std::unexpected<Error> usbError(const char* what, int rc) {
  const ErrorCode code = rc == LIBUSB_ERROR_NO_DEVICE ? ErrorCode::Disconnected
                         : rc == LIBUSB_ERROR_TIMEOUT ? ErrorCode::Timeout
                                                      : ErrorCode::Io;
  return fail(code, std::string("libusb ") + what + ": " + libusb_error_name(rc));
}

class LibusbFalcon final : public FalconUsb {
 public:
  LibusbFalcon(libusb_context* ctx, libusb_device_handle* h, std::string where) : ctx_(ctx), h_(h), where_(std::move(where)) {}
  ~LibusbFalcon() override {
    libusb_release_interface(h_, 0);
    libusb_close(h_);
    libusb_exit(ctx_);
  }
  Status control(std::uint8_t request, std::uint16_t value) override {
    const int rc = libusb_control_transfer(h_, 0x40, request, value, 0, nullptr, 0, kControlTimeoutMs);
    if (rc < 0) return usbError("control transfer", rc);
    return {};
  }
  Status write(std::span<const std::uint8_t> bytes) override {
    int done = 0;
    const int rc = libusb_bulk_transfer(h_, kOut, const_cast<unsigned char*>(bytes.data()), static_cast<int>(bytes.size()), &done, kControlTimeoutMs);
    if (rc < 0) return usbError("bulk write", rc);
    if (done != static_cast<int>(bytes.size())) return fail(ErrorCode::Io, "libusb bulk write: short write");
    return {};
  }
  Result<std::size_t> read(std::span<std::uint8_t> into, int timeoutMs) override {
    int done = 0;
    const int rc = libusb_bulk_transfer(h_, kIn, into.data(), static_cast<int>(into.size()), &done, static_cast<unsigned>(timeoutMs));
    if (rc == LIBUSB_ERROR_TIMEOUT) return static_cast<std::size_t>(done);  // nothing this tick
    if (rc < 0) return usbError("bulk read", rc);
    return static_cast<std::size_t>(done);
  }
  std::string describe() const override { return where_; }

 private:
  libusb_context* ctx_;
  libusb_device_handle* h_;
  std::string where_;
};

}  // namespace

Result<std::unique_ptr<FalconUsb>> openLibusbFalcon(int index) {
  libusb_context* ctx = nullptr;
  if (int rc = libusb_init(&ctx); rc < 0) return usbError("init", rc);
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx, &list);
  libusb_device_handle* handle = nullptr;
  int seen = 0, rc = 0;
  std::string where;
  for (ssize_t i = 0; i < n && handle == nullptr; ++i) {
    libusb_device_descriptor desc{};
    if (libusb_get_device_descriptor(list[i], &desc) < 0 || desc.idVendor != kVendorId || desc.idProduct != kProductId) continue;
    if (seen++ != index) continue;
    rc = libusb_open(list[i], &handle);
    where = "USB bus " + std::to_string(libusb_get_bus_number(list[i])) + " device " + std::to_string(libusb_get_device_address(list[i]));
  }
  if (list) libusb_free_device_list(list, 1);
  if (handle == nullptr) {
    libusb_exit(ctx);
    if (rc < 0) return usbError("open (see systemd/ udev rules for permissions)", rc);
    return fail(ErrorCode::NotFound, "no Novint Falcon (0403:cb48) #" + std::to_string(index) + " on USB (" + std::to_string(seen) + " found)");
  }
  if (int c = libusb_claim_interface(handle, 0); c < 0) {
    libusb_close(handle);
    libusb_exit(ctx);
    return usbError("claim interface 0", c);
  }
  return std::unique_ptr<FalconUsb>(std::make_unique<LibusbFalcon>(ctx, handle, where));
}

}  // namespace imp::drivers::falcon
