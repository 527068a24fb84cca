#pragma once
// The openhaptics driver's entry for the composition root (generated call; see
// drivers/CMakeLists.txt's imp_driver() lines).
#include "drivers/openhaptics/hd_device.hpp"
#include "hal/registry.hpp"

namespace imp::drivers::openhaptics {

inline void registerBackends(DeviceRegistry& registry) { registerOpenHaptics(registry); }

}  // namespace imp::drivers::openhaptics
