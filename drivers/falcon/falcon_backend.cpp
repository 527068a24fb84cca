// The "falcon" backend's config: keys are listed in falcon_device.hpp.
#include "drivers/falcon/falcon_device.hpp"
#include "drivers/falcon/falcon_firmware.hpp"
#include "hal/servo_rate.hpp"
#include "runtime/core/geometry_params.hpp"

namespace imp::drivers::falcon {
namespace {

Status parseWorkspace(const ParamNode& p, HapticLimits& limits) {
  limits.workspaceMin = workspaceCentre() - Eigen::Vector3d::Constant(0.05);
  limits.workspaceMax = workspaceCentre() + Eigen::Vector3d::Constant(0.05);
  return config::parseBox(p.find("workspace"), limits.workspaceMin, limits.workspaceMax);
}

Result<FalconConfig> parseConfig(const ParamNode& p) {
  if (auto s = p.checkKeys({"backend", "required", "index", "firmware", "max_force_n", "servo_hz", "counts_per_nm", "workspace",
                           "reconnect_ms"}); !s)
    return std::unexpected(s.error());
  FalconConfig c;
  auto index = p.getOr<int>("index", 0);
  auto force = p.getOr<double>("max_force_n", 8.0);
  auto hz = readServoHz(p, "servo_hz", 1000);
  auto gain = p.getOr<double>("counts_per_nm", 10000);
  auto reconnect = p.getOr<int>("reconnect_ms", 1000);
  for (const Error* e : {index ? nullptr : &index.error(), force ? nullptr : &force.error(), hz ? nullptr : &hz.error(),
                         gain ? nullptr : &gain.error(), reconnect ? nullptr : &reconnect.error()})
    if (e) return std::unexpected(*e);
  if (*index < 0) return p.find("index")->error("must be >= 0");
  if (!(*force > 0)) return p.find("max_force_n")->error("must be > 0");
  if (!(*gain > 0)) return p.find("counts_per_nm")->error("must be > 0");
  if (*reconnect < 0 || *reconnect > 600'000) return p.find("reconnect_ms")->error("must be within [0, 600000] ms");
  c.reconnectMs = *reconnect;
  c.index = *index, c.limits.maxForceN = *force, c.limits.nominalServoHz = *hz, c.countsPerNm = *gain;
  if (auto s = parseWorkspace(p, c.limits); !s) return std::unexpected(s.error());
  if (const ParamNode* fw = p.find("firmware")) {
    auto path = fw->as<std::string>();
    if (!path) return std::unexpected(path.error());
    auto bytes = readFirmwareFile(*path, fw->where());
    if (!bytes) return std::unexpected(bytes.error());
    c.firmware = std::move(*bytes);
  }
  return c;
}

}  // namespace

void registerFalcon(DeviceRegistry& registry, FalconOpener opener) {
  registry.add<HapticDevice>("falcon", [opener](const DeviceRequest& req) -> Result<std::unique_ptr<HapticDevice>> {
    auto config = parseConfig(req.params);
    if (!config) return std::unexpected(config.error());
    auto usb = opener(config->index);
    if (!usb) return withContext(usb.error(), req.params.where() + ": ");
    auto device = std::make_unique<FalconDevice>(req.name, std::move(*usb), std::move(*config), opener);
    if (auto s = device->connect(); !s) return withContext(s.error(), req.params.where() + ": ");
    return std::unique_ptr<HapticDevice>(std::move(device));
  });
}

}  // namespace imp::drivers::falcon
