#include "sim_devices/register_cameras.hpp"

#include "sim_devices/replay_camera.hpp"
#include "sim_devices/sim_camera.hpp"

namespace imp::sim {

void registerSimCameras(DeviceRegistry& registry) {
  registry.add<StereoCamera>("sim", &SimCamera::create);
  registry.add<StereoCamera>("replay", &ReplayCamera::create);
}

}  // namespace imp::sim
