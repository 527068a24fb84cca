#pragma once
// Display backend "file": writes composited stereo frames as PNG files, side by
// side (left | right) or one file per eye - the headless output of CI and of
// `scripts/run`.
#include "hal/registry.hpp"

namespace imp::drivers {

void registerFileDisplay(DeviceRegistry& registry);

}  // namespace imp::drivers
