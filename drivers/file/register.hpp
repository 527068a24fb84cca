#pragma once
// The file driver's entry for the composition root, which calls
// imp::drivers::file::registerBackends() for every driver built in (the call is generated
// from drivers/CMakeLists.txt's imp_driver() lines; see README "Extending").
#include "hal/registry.hpp"
#include "drivers/file/file_display.hpp"

namespace imp::drivers::file {

inline void registerBackends(DeviceRegistry& registry) { drivers::registerFileDisplay(registry); }

}  // namespace imp::drivers::file
