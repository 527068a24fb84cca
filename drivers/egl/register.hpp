#pragma once
// The egl driver's entry for the composition root, which calls
// imp::drivers::egl::registerBackends() for every driver built in (the call is generated
// from drivers/CMakeLists.txt's imp_driver() lines; see README "Extending").
#include "hal/registry.hpp"
#include "drivers/egl/register_egl.hpp"

namespace imp::drivers::egl {

inline void registerBackends(DeviceRegistry& registry) { drivers::registerEglDisplays(registry); }

}  // namespace imp::drivers::egl
