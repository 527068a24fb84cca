#pragma once
// The falcon driver's entry for the composition root (generated call; see
// drivers/CMakeLists.txt's imp_driver() lines).
#include "drivers/falcon/falcon_device.hpp"
#include "hal/registry.hpp"

namespace imp::drivers::falcon {

inline void registerBackends(DeviceRegistry& registry) { registerFalcon(registry); }

}  // namespace imp::drivers::falcon
