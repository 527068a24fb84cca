#pragma once
// `imp devices`' probe: what is plugged in, whatever the rig config says - the video
// devices with their formats, HID devices, GPIO chips - through each driver built into
// this binary, so that a user can fill in a rig config (like `v4l2-ctl --list-devices`).
// Each driver lists and formats its own findings; the probe headers are plain structs, so
// this compiles with any driver off.
#include <string>

#include "drivers/gpiod/gpio_probe.hpp"
#include "drivers/hidapi/hid_probe.hpp"
#include "drivers/v4l2/v4l2_probe.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/probe_section.hpp"

namespace imp::app {

struct HardwareProbe {
  ProbeSection<drivers::VideoDeviceInfo> video;
  ProbeSection<drivers::HidDeviceInfo> hid;
  ProbeSection<drivers::GpioChipInfo> gpio;
};

// Probes the real devices through every driver built in.
HardwareProbe probeHardware();

// Human lines, grouped per camera like v4l2-ctl; "none plugged in" for an empty section.
std::string probeText(const HardwareProbe& probe);
// {"video": {"built": true, "devices": [...]}, "hid": {...}, "gpio": {...}}
json::Json probeJson(const HardwareProbe& probe);

}  // namespace imp::app
