#include "runtime/app/rig_builder.hpp"

#include "runtime/pipeline/rig_open.hpp"
#include "sim_devices/register_cameras.hpp"
#include "sim_devices/register_inputs.hpp"
#include "sim_devices/sim_context.hpp"
#ifdef IMP_HAVE_DRIVER_EGL
#include "drivers/egl/egl_headless.hpp"
#endif

namespace imp::app {

void registerDrivers(DeviceRegistry& registry);  // registered_drivers.cpp, generated

namespace {

template <class D>
Result<std::string> describe(Result<std::unique_ptr<D>> device) {
  if (!device) return std::unexpected(device.error());
  return (*device)->describe();
}

Result<std::string> describeDevice(const std::string& key, const DeviceRegistry& registry, const DeviceRequest& r) {
  if (key == "camera") return describe(registry.create<StereoCamera>(r));
  if (key == "switch") return describe(registry.create<Switch>(r));
  if (key == "encoder") return describe(registry.create<Encoder>(r));
  if (key == "haptic") return describe(registry.create<HapticDevice>(r));
  if (key == "display") return describe(registry.create<Display>(r));
  return r.params.error("unknown device '" + key + "' (expected camera, switch, encoder, haptic, display)",
                        ErrorCode::NotFound);
}

}  // namespace

void registerBackends(DeviceRegistry& registry) {
  sim::registerSimCameras(registry);
  sim::registerSimInputs(registry);
  registerDrivers(registry);
}

void provideRigContext(RigContext& context, const ParamNode& config,
                       std::shared_ptr<const product::ProductModel> product) {
  if (product) context.provide<product::ProductModel>(product::kRigContextKey, std::move(product));
  if (const ParamNode* scenario = config.find("scenario")) sim::provideScenario(context, *scenario);
}

Result<pipeline::Rig> buildRig(const ParamNode& config, std::shared_ptr<const product::ProductModel> product,
                               const DeviceRegistry& registry, const std::string& outputDir) {
  // The product model goes in through openRig; the rest of the context as provideRigContext says.
  return pipeline::openRig(config, std::move(product), registry, outputDir,
                           [&](RigContext& context) { provideRigContext(context, config, nullptr); });
}

Result<pipeline::Rig> buildRig(const ParamNode& config, const std::string& outputDir) {
  auto product = product::ProductModel::parse(config);
  if (!product) return std::unexpected(product.error());
  DeviceRegistry registry;
  registerBackends(registry);
  return buildRig(config, std::make_shared<const product::ProductModel>(std::move(*product)), registry, outputDir);
}

std::vector<DeviceReport> probeDevices(const ParamNode& config, const DeviceRegistry& registry,
                                       const std::string& outputDir) {
  auto devices = config.atPath({"rig", "devices"});
  if (!devices) return {{"rig.devices", "", false, true, true, devices.error().message}};
  auto product = product::ProductModel::parse(config);
  if (!product) return {{"product", "", false, true, true, product.error().message}};
  RigContext context;
  context.outputDir = outputDir;
  provideRigContext(context, config, std::make_shared<const product::ProductModel>(std::move(*product)));
  std::vector<DeviceReport> reports;
  for (const auto& [key, node] : (*devices)->members()) {
    DeviceReport r;
    r.key = node.path();
    r.backend = node.getOr<std::string>("backend", "?").value_or("?");
    const bool requiredDefault = key == "camera" || key == "display";
    r.required = node.getOr<bool>("required", requiredDefault).value_or(requiredDefault);
    const Result<std::string> described = describeDevice(key, registry, DeviceRequest{key, node, context});
    r.opened = described.has_value();
    r.configError = !r.opened && pipeline::isConfigError(described.error());
    r.detail = described ? *described : described.error().message;
    reports.push_back(std::move(r));
  }
  return reports;
}

Result<std::unique_ptr<GpuSurface>> createHeadlessGpu(const std::string& platform, const std::string& device) {
#ifdef IMP_HAVE_DRIVER_EGL
  auto surface = drivers::createHeadlessSurface(platform, device);
  if (surface) (*surface)->releaseCurrent();
  return surface;
#else
  return fail(ErrorCode::Unsupported, "this imp was built without the egl driver (IMP_DRIVER_EGL=OFF): no GL context for '" +
                                          platform + (device.empty() ? "'" : "' on " + device));
#endif
}

}  // namespace imp::app
