#include "drivers/egl/kms_device.hpp"

#include "runtime/core/log.hpp"

namespace imp::drivers::egl {

bool hasConnectedOutput(const KmsResources& resources, const std::string& wanted) {
  for (const KmsConnector& c : resources.connectors)
    if ((wanted == "auto" || c.name == wanted) && c.connected && !c.modes.empty()) return true;
  return false;
}

Result<OpenedKmsDevice> openKmsDevice(KmsIo& io, const std::string& wanted, const std::string& connector) {
  if (wanted != "auto") {
    if (auto s = io.open(wanted); !s) return std::unexpected(s.error());
    auto resources = io.resources();
    if (!resources) return std::unexpected(resources.error());
    return OpenedKmsDevice{wanted, std::move(*resources)};
  }
  auto devices = io.devices();
  if (!devices) return std::unexpected(devices.error());
  const std::string output = connector == "auto" ? "a connected output" : "'" + connector + "' connected";
  const std::string missing = connector == "auto" ? "nothing connected" : "'" + connector + "' not connected";
  std::string tried;
  for (const KmsDeviceNode& device : *devices) {
    // Render-only nodes (a compute GPU, vgem) cannot modeset: kmscube skips them too.
    if (device.primary.empty()) continue;
    if (!tried.empty()) tried += "; ";
    if (auto s = io.open(device.primary); !s) {
      tried += s.error().message;
      continue;
    }
    auto resources = io.resources();
    if (!resources) {
      tried += resources.error().message;
      continue;
    }
    const std::string driver = resources->driver.empty() ? "?" : resources->driver;
    if (!hasConnectedOutput(*resources, connector)) {
      tried += device.primary + " (" + driver + "): " + missing;
      continue;
    }
    log::get("egl")->info("egl-kms device auto: {} ({}), the first DRM card with {}", device.primary, driver, output);
    return OpenedKmsDevice{device.primary, std::move(*resources)};
  }
  if (tried.empty()) return fail(ErrorCode::Disconnected, "auto: drmGetDevices2 lists no DRM card with a primary node");
  return fail(ErrorCode::Disconnected, "auto: no DRM card has " + output + " (" + tried + ")");
}

}  // namespace imp::drivers::egl
