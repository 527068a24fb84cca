#pragma once
// The hidapi driver's entry for the composition root, which calls
// imp::drivers::hidapi::registerBackends() for every driver built in (the call is generated
// from drivers/CMakeLists.txt's imp_driver() lines; see README "Extending").
#include "hal/registry.hpp"
#include "drivers/hidapi/hid_devices.hpp"

namespace imp::drivers::hidapi {

inline void registerBackends(DeviceRegistry& registry) { drivers::registerHidapiDevices(registry); }

}  // namespace imp::drivers::hidapi
