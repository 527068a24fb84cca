#pragma once
// The v4l2 driver's entry for the composition root, which calls
// imp::drivers::v4l2::registerBackends() for every driver built in (the call is generated
// from drivers/CMakeLists.txt's imp_driver() lines; see README "Extending").
#include "hal/registry.hpp"
#include "drivers/v4l2/v4l2_stereo_camera.hpp"

namespace imp::drivers::v4l2 {

inline void registerBackends(DeviceRegistry& registry) { drivers::registerV4l2Camera(registry); }

}  // namespace imp::drivers::v4l2
