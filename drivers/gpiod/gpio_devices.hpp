#pragma once
// Backend "gpiod": the glove's micro-switch on one GPIO line (both edges,
// debounced) and the knob's quadrature encoder on two. The line access is behind
// GpioLines, so the logic is tested without hardware.
#include <functional>

#include "drivers/gpiod/gpio_lines.hpp"
#include "hal/registry.hpp"

namespace imp::drivers {

using GpioOpener = std::function<Result<std::unique_ptr<GpioLines>>(const GpioRequest&)>;

// Registers "gpiod" for Switch and Encoder; `opener` is the seam (libgpiod by default).
void registerGpiodDevices(DeviceRegistry& registry, GpioOpener opener = openLibgpiodLines);

}  // namespace imp::drivers
