#pragma once
// The rig of a run config (runtime/pipeline/rig_open.hpp) with every backend built into this
// binary, its context filled with what backends share: the product model and the scenario.
#include <memory>
#include <string>
#include <vector>

#include "hal/registry.hpp"
#include "runtime/core/product/product_model.hpp"
#include "runtime/pipeline/rig.hpp"

namespace imp::app {

// Fills the registry with every backend built into this binary: the simulated ones and
// the drivers that drivers/CMakeLists.txt enabled (registered_drivers.cpp, generated).
void registerBackends(DeviceRegistry& registry);
// The drivers built in, in registration order ("file", "gpiod", ...).
std::vector<std::string> builtDrivers();

// What a rig built from `config` shares with its backends: the product model (under
// product::kRigContextKey) and the run config's `scenario` (for the simulated devices).
void provideRigContext(RigContext& context, const ParamNode& config,
                       std::shared_ptr<const product::ProductModel> product);

Result<pipeline::Rig> buildRig(const ParamNode& config, std::shared_ptr<const product::ProductModel> product,
                               const DeviceRegistry& registry, const std::string& outputDir);

// The same with the product model parsed from `config` and every backend built in: for
// the commands that open a rig without a frame loop (bench vision, calibrate color
// --live). The product model is then in the rig's context (product::kRigContextKey).
Result<pipeline::Rig> buildRig(const ParamNode& config, const std::string& outputDir);

// For `imp devices`: every configured device, opened or with its error.
struct DeviceReport {
  std::string key;      // "devices.camera"
  std::string backend;
  bool opened = false;
  bool required = false;
  bool configError = false;  // the failure is the config's (bad key or value), not the device's
  std::string detail;        // describe() or the error message
};
std::vector<DeviceReport> probeDevices(const ParamNode& config, const DeviceRegistry& registry,
                                       const std::string& outputDir);

// A headless OpenGL ES context for the compositor when the display has none (drivers/egl;
// `platform` and `device` as in render.headless_platform and render.headless_device).
// Released from the calling thread, so the frame loop's thread can take it.
// Unsupported when the egl driver is not built.
Result<std::unique_ptr<GpuSurface>> createHeadlessGpu(const std::string& platform, const std::string& device = "");


}  // namespace imp::app
