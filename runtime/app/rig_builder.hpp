#pragma once
// Opens the devices a run config names under `devices:`, through the registry.
#include <string>
#include <vector>

#include "hal/registry.hpp"
#include "runtime/pipeline/rig.hpp"

namespace imp::app {

// Fills the registry with every backend built into this binary.
void registerBackends(DeviceRegistry& registry);

Result<pipeline::Rig> buildRig(const ParamNode& config, const DeviceRegistry& registry,
                               const std::string& outputDir);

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
// `platform` as in render.headless_platform). Released from the calling thread, so the
// frame loop's thread can take it. Unsupported when the egl driver is not built.
Result<std::unique_ptr<GpuSurface>> createHeadlessGpu(const std::string& platform);

// True when the error is about the config itself (unknown key/backend, bad value).
bool isConfigError(const Error& error);

}  // namespace imp::app
