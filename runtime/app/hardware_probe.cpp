#include "runtime/app/hardware_probe.hpp"

namespace imp::app {
namespace {

// Each driver's formatting where it is built in; a section of a driver left out says so.
#ifdef IMP_HAVE_DRIVER_V4L2
constexpr ProbeFormat<drivers::VideoDeviceInfo> kVideo{drivers::videoDevicesText, drivers::videoDeviceJson};
#else
constexpr ProbeFormat<drivers::VideoDeviceInfo> kVideo{};
#endif
#ifdef IMP_HAVE_DRIVER_HIDAPI
constexpr ProbeFormat<drivers::HidDeviceInfo> kHid{drivers::hidDevicesText, drivers::hidDeviceJson};
#else
constexpr ProbeFormat<drivers::HidDeviceInfo> kHid{};
#endif
#ifdef IMP_HAVE_DRIVER_GPIOD
constexpr ProbeFormat<drivers::GpioChipInfo> kGpio{drivers::gpioChipsText, drivers::gpioChipJson};
#else
constexpr ProbeFormat<drivers::GpioChipInfo> kGpio{};
#endif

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
  return probeSectionText("Video devices (V4L2)", probe.video, "v4l2", kVideo) +
         probeSectionText("HID devices (hidapi)", probe.hid, "hidapi", kHid) +
         probeSectionText("GPIO chips (libgpiod)", probe.gpio, "gpiod", kGpio);
}

json::Json probeJson(const HardwareProbe& probe) {
  return {{"video", probeSectionJson(probe.video, "devices", kVideo)},
          {"hid", probeSectionJson(probe.hid, "devices", kHid)},
          {"gpio", probeSectionJson(probe.gpio, "chips", kGpio)}};
}

}  // namespace imp::app
