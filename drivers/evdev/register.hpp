#pragma once
// The evdev driver's entry for the composition root, which calls
// imp::drivers::evdev::registerBackends() for every driver built in (the call is generated
// from drivers/CMakeLists.txt's imp_driver() lines).
#include "drivers/evdev/evdev_devices.hpp"
#include "hal/registry.hpp"

namespace imp::drivers::evdev {

inline void registerBackends(DeviceRegistry& registry) { drivers::registerEvdevDevices(registry); }

}  // namespace imp::drivers::evdev
