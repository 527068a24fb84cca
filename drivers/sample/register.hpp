#pragma once
// The sample driver's entry for the composition root, which calls
// imp::drivers::sample::registerBackends() for every driver built in (the call is
// generated from drivers/CMakeLists.txt's imp_driver() lines). Copy and rename.
#include "drivers/sample/sample_switch.hpp"
#include "hal/registry.hpp"

namespace imp::drivers::sample {

inline void registerBackends(DeviceRegistry& registry) {
  registry.add<Switch>("sample", [](const DeviceRequest& request) -> Result<std::unique_ptr<Switch>> {
    auto config = parseSampleSwitchConfig(request.params);
    if (!config) return std::unexpected(config.error());
    return openSampleSwitch(request.name, *config);
  });
}

}  // namespace imp::drivers::sample
