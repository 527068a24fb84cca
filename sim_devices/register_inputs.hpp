#pragma once
// Registers the simulated input backends: "sim" for switch, encoder and haptic
// device, and "null" for those and the display. The composition root calls it.
#include "hal/registry.hpp"

namespace imp::sim {

void registerSimInputs(DeviceRegistry& registry);

}  // namespace imp::sim
