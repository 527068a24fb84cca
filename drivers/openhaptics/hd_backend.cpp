// The "openhaptics" backend's config (keys in hd_device.hpp) and hdInitDevice.
#include "drivers/openhaptics/hd_device.hpp"
#include "hal/servo_rate.hpp"
#include "runtime/core/geometry_params.hpp"
#include "runtime/core/log.hpp"

namespace imp::drivers::openhaptics {
namespace {

Status parseWorkspace(const ParamNode& p, HapticLimits& limits) {
  // The Touch's usable box, roughly (160 x 120 x 70 mm about the HD origin).
  limits.workspaceMin = Eigen::Vector3d(-0.08, -0.06, -0.035);
  limits.workspaceMax = -limits.workspaceMin;
  return config::parseBox(p.find("workspace"), limits.workspaceMin, limits.workspaceMax);
}

Result<HdConfig> parseConfig(const ParamNode& p) {
  if (auto s = p.checkKeys({"backend", "required", "library", "device", "max_force_n", "servo_hz", "stale_ms", "workspace"}); !s)
    return std::unexpected(s.error());
  HdConfig c;
  auto lib = p.getOr<std::string>("library", c.library);
  auto dev = p.getOr<std::string>("device", "");
  auto force = p.getOr<double>("max_force_n", 0);  // 0: the device's own limit
  auto hz = readServoHz(p, "servo_hz", 1000);
  auto stale = p.getOr<double>("stale_ms", 50);
  for (const Error* e : {lib ? nullptr : &lib.error(), dev ? nullptr : &dev.error(), force ? nullptr : &force.error(),
                         hz ? nullptr : &hz.error(), stale ? nullptr : &stale.error()})
    if (e) return std::unexpected(*e);
  if (lib->empty()) return p.find("library")->error("must name a library");
  if (p.find("max_force_n") && !(*force > 0)) return p.find("max_force_n")->error("must be > 0");
  if (!(*stale > 0)) return p.find("stale_ms")->error("must be > 0");
  c.library = *lib, c.device = *dev, c.limits.maxForceN = *force, c.limits.nominalServoHz = *hz;
  c.staleNs = static_cast<TimestampNs>(*stale * 1e6);
  if (auto s = parseWorkspace(p, c.limits); !s) return std::unexpected(s.error());
  return c;
}

// The device's own force limits (hdGetDoublev, HD_NOMINAL_MAX_*) and calibration
// style (hdGetIntegerv(HD_CALIBRATION_STYLE)), read once the device is current.
// max_force_n may lower the limit, never raise it past what the device says it has.
Status readDeviceLimits(const HdApi& api, const DeviceRequest& req, HdConfig& c) {
  api.getDoublev(HD_NOMINAL_MAX_FORCE, &c.nominalMaxForceN);
  api.getDoublev(HD_NOMINAL_MAX_CONTINUOUS_FORCE, &c.nominalContinuousForceN);
  int styles = 0;
  api.getIntegerv(HD_CALIBRATION_STYLE, &styles);
  c.calibrationStyle = pickCalibrationStyle(styles);
  if (const HDErrorInfo e = api.getError(); e.errorCode != HD_SUCCESS)
    return fail(ErrorCode::Io, req.params.where() + ": reading the device's force limits: " + describeHdError(api, e));
  auto log = log::get("openhaptics");
  const ParamNode* key = req.params.find("max_force_n");
  if (!(c.nominalMaxForceN > 0)) {
    if (!key) return fail(ErrorCode::InvalidArgument, req.params.where() + ": the device reports no HD_NOMINAL_MAX_FORCE; set max_force_n");
    log->warn("{}: the device reports no HD_NOMINAL_MAX_FORCE; using max_force_n {} N", req.params.where(), c.limits.maxForceN);
  } else if (!key) {
    c.limits.maxForceN = c.nominalMaxForceN;
  } else if (c.limits.maxForceN > c.nominalMaxForceN) {
    log->warn("{}: max_force_n {} N is above the device's HD_NOMINAL_MAX_FORCE {} N; using the device's", key->where(),
              c.limits.maxForceN, c.nominalMaxForceN);
    c.limits.maxForceN = c.nominalMaxForceN;
  }
  log->info("{}: force limit {} N (device: {} N peak, {} N continuous), calibration style {:#x} of {:#x}", req.params.where(),
            c.limits.maxForceN, c.nominalMaxForceN, c.nominalContinuousForceN, c.calibrationStyle, styles);
  return {};
}

Result<std::unique_ptr<HapticDevice>> open(const DeviceRequest& req) {
  auto config = parseConfig(req.params);
  if (!config) return std::unexpected(config.error());
  const ParamNode* libNode = req.params.find("library");
  auto api = loadHdApi(config->library, libNode ? libNode->where() : req.params.where() + ": library");
  if (!api) return std::unexpected(api.error());
  const HHD handle = api->initDevice(config->device.empty() ? HD_DEFAULT_DEVICE : config->device.c_str());
  const HDErrorInfo e = api->getError();
  if (handle == HD_INVALID_HANDLE || e.errorCode != HD_SUCCESS)
    return fail(ErrorCode::NotFound, req.params.where() + ": hdInitDevice(" + (config->device.empty() ? "default" : config->device) +
                                         "): " + describeHdError(*api, e) + " (is the device plugged in and set up in Touch Setup?)");
  if (auto s = readDeviceLimits(*api, req, *config); !s) {
    api->disableDevice(handle);
    return std::unexpected(s.error());
  }
  return std::unique_ptr<HapticDevice>(std::make_unique<HdDevice>(req.name, *api, handle, std::move(*config)));
}

}  // namespace

void registerOpenHaptics(DeviceRegistry& registry) { registry.add<HapticDevice>("openhaptics", open); }

}  // namespace imp::drivers::openhaptics
