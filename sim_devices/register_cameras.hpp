#pragma once
#include "hal/registry.hpp"

namespace imp::sim {

// Registers camera backends "sim" (rendered world with ground truth) and "replay".
void registerSimCameras(DeviceRegistry& registry);

}  // namespace imp::sim
