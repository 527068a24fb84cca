#pragma once
// The tests' rig of the simulated backends: a run config's `rig.devices` opened as `imp run`
// opens them (pipeline::openRig), through a registry of the simulator's backends only (a
// config's display goes null first: config::useNullDisplay), the scenario in the rig's
// context; and the headless GL context of drivers/egl where it is built.
#include <memory>
#include <string>

#include "hal/registry.hpp"
#include "runtime/pipeline/rig_open.hpp"
#include "sim_devices/register_cameras.hpp"
#include "sim_devices/register_inputs.hpp"
#include "sim_devices/sim_context.hpp"
#ifdef IMP_HAVE_DRIVER_EGL
#include "drivers/egl/egl_headless.hpp"
#endif

namespace imp::test {

inline const DeviceRegistry& simRegistry() {
  static const DeviceRegistry registry = [] {
    DeviceRegistry r;
    sim::registerSimCameras(r);
    sim::registerSimInputs(r);
    return r;
  }();
  return registry;
}

inline Result<pipeline::Rig> openSimRig(const ParamNode& config, std::shared_ptr<const product::ProductModel> product,
                                        const std::string& outputDir) {
  return pipeline::openRig(config, std::move(product), simRegistry(), outputDir, [&](RigContext& context) {
    if (const ParamNode* scenario = config.find("scenario")) sim::provideScenario(context, *scenario);
  });
}

inline Result<std::unique_ptr<GpuSurface>> headlessGpu(const std::string& platform, const std::string& device) {
#ifdef IMP_HAVE_DRIVER_EGL
  auto surface = drivers::createHeadlessSurface(platform, device);
  if (surface) (*surface)->releaseCurrent();
  return surface;
#else
  return fail(ErrorCode::Unsupported, "built without the egl driver: no GL context for '" + platform + device + "'");
#endif
}

}  // namespace imp::test
