#pragma once
// The gpiod driver's entry for the composition root, which calls
// imp::drivers::gpiod::registerBackends() for every driver built in (the call is generated
// from drivers/CMakeLists.txt's imp_driver() lines; see README "Extending").
#include "hal/registry.hpp"
#include "drivers/gpiod/gpio_devices.hpp"

namespace imp::drivers::gpiod {

inline void registerBackends(DeviceRegistry& registry) { drivers::registerGpiodDevices(registry); }

}  // namespace imp::drivers::gpiod
