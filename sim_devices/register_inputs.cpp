#include "sim_devices/register_inputs.hpp"

#include <memory>

#include "sim_devices/null_devices.hpp"
#include "sim_devices/replay_inputs.hpp"
#include "sim_devices/sim_encoder.hpp"
#include "sim_devices/sim_haptic.hpp"
#include "sim_devices/sim_switch.hpp"

namespace imp::sim {

void registerSimInputs(DeviceRegistry& registry) {
  registry.add<Switch>("sim", makeSimSwitch);
  registry.add<Encoder>("sim", makeSimEncoder);
  registry.add<HapticDevice>("sim", makeSimHaptic);
  registry.add<Switch>("replay", makeReplaySwitch);
  registry.add<Encoder>("replay", makeReplayEncoder);

  // Null devices stand in for whatever failed, so they ignore that device's params.
  registry.add<Switch>("null", [](const DeviceRequest& r) -> Result<std::unique_ptr<Switch>> {
    return std::make_unique<NullSwitch>(r.name);
  });
  registry.add<Encoder>("null", [](const DeviceRequest& r) -> Result<std::unique_ptr<Encoder>> {
    return std::make_unique<NullEncoder>(r.name);
  });
  registry.add<HapticDevice>("null",
                             [](const DeviceRequest& r) -> Result<std::unique_ptr<HapticDevice>> {
                               return std::make_unique<NullHaptic>(r.name);
                             });
  registry.add<Display>("null", [](const DeviceRequest& r) -> Result<std::unique_ptr<Display>> {
    return std::make_unique<NullDisplay>(r.name);
  });
}

}  // namespace imp::sim
