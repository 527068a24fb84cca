#pragma once
// Backend "hidapi": the glove's switch and the knob's dial as HID devices, with the
// report layout from config. A switch and a knob on one device (VID:PID:serial)
// share one reader, so neither steals the other's reports.
#include <functional>

#include "drivers/hidapi/hid_source.hpp"
#include "hal/registry.hpp"

namespace imp::drivers {

using HidOpener = std::function<Result<std::unique_ptr<HidSource>>(const HidSpec&)>;

void registerHidapiDevices(DeviceRegistry& registry, HidOpener opener = openHidapiSource);

}  // namespace imp::drivers
