#pragma once
// Backend "evdev": a switch and a knob on a device the kernel turns into input events
// - the Griffin PowerMate (077d:0410), which the HID core ignores (hid-quirks.c
// hid_ignore_list) and drivers/input/misc/powermate.c claims, so hidapi never sees it -
// or any other knob or switch with an event node. A switch and a knob on one device
// share one reader, so neither steals the other's events.
#include <functional>

#include "drivers/evdev/evdev_source.hpp"
#include "hal/registry.hpp"

namespace imp::drivers {

using EvdevOpener = std::function<Result<std::unique_ptr<EvdevSource>>(const EvdevSpec&)>;

// Registers "evdev" for Switch and Encoder; `opener` is the seam (libevdev by default).
void registerEvdevDevices(DeviceRegistry& registry, EvdevOpener opener = openLibevdevSource);

}  // namespace imp::drivers
