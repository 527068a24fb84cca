#include "runtime/app/rig_builder.hpp"

#include "runtime/core/log.hpp"
#include "sim_devices/null_devices.hpp"
#include "sim_devices/register_cameras.hpp"
#include "sim_devices/register_inputs.hpp"
#include "sim_devices/sim_context.hpp"
#ifdef IMP_HAVE_DRIVER_EGL
#include "drivers/egl/egl_headless.hpp"
#endif

namespace imp::app {

void registerDrivers(DeviceRegistry& registry);  // registered_drivers.cpp, generated

namespace {

// One device slot of a rig: its key, whether a rig must have it, and the null device an
// optional one falls back to.
template <class D>
struct Slot {
  const char* key;
  bool requiredByDefault;
  std::unique_ptr<D> (*makeNull)(const std::string& name);
};

template <class D, class Null>
std::unique_ptr<D> makeNullDevice(const std::string& name) {
  return std::make_unique<Null>(name);
}

// Opens one device; an optional one that is absent or fails becomes its null device.
template <class D>
Result<std::unique_ptr<D>> openDevice(const ParamNode& devices, const DeviceRegistry& registry, RigContext& context,
                                      const Slot<D>& slot) {
  const ParamNode* node = devices.find(slot.key);
  if (node == nullptr) {
    if (slot.requiredByDefault || slot.makeNull == nullptr)
      return devices.error(std::string("missing required device '") + slot.key + "'", ErrorCode::NotFound);
    return slot.makeNull(slot.key);
  }
  auto required = node->getOr<bool>("required", slot.requiredByDefault);
  if (!required) return std::unexpected(required.error());
  auto device = registry.create<D>(DeviceRequest{slot.key, *node, context});
  if (device) return device;
  if (*required || isConfigError(device.error()) || slot.makeNull == nullptr)
    return withContext(device.error(), node->where() + ": ");
  log::get("rig")->warn("{}: optional device failed to open, using a null device: {}", node->where(),
                        device.error().message);
  return slot.makeNull(slot.key);
}

template <class D>
Status open(const ParamNode& devices, const DeviceRegistry& registry, RigContext& context, const Slot<D>& slot,
            std::unique_ptr<D>& into) {
  auto device = openDevice<D>(devices, registry, context, slot);
  if (!device) return std::unexpected(device.error());
  into = std::move(*device);
  return {};
}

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

bool isConfigError(const Error& error) {
  return error.code == ErrorCode::InvalidArgument || error.code == ErrorCode::NotFound;
}

void provideRigContext(RigContext& context, const ParamNode& config,
                       std::shared_ptr<const product::ProductModel> product) {
  if (product) context.provide<product::ProductModel>(product::kRigContextKey, std::move(product));
  if (const ParamNode* scenario = config.find("scenario")) sim::provideScenario(context, *scenario);
}

Result<pipeline::Rig> buildRig(const ParamNode& config, std::shared_ptr<const product::ProductModel> product,
                               const DeviceRegistry& registry, const std::string& outputDir) {
  auto devices = config.atPath({"rig", "devices"});
  if (!devices) return std::unexpected(devices.error());
  const ParamNode& d = **devices;
  if (auto s = d.checkKeys({"camera", "switch", "encoder", "haptic", "display"}); !s) return std::unexpected(s.error());
  pipeline::Rig rig;
  rig.context.outputDir = outputDir;
  provideRigContext(rig.context, config, std::move(product));
  RigContext& c = rig.context;
  Status s = open<StereoCamera>(d, registry, c, {"camera", true, nullptr}, rig.camera);
  if (s) s = open<Switch>(d, registry, c, {"switch", false, &makeNullDevice<Switch, sim::NullSwitch>}, rig.glove);
  if (s) s = open<Encoder>(d, registry, c, {"encoder", false, &makeNullDevice<Encoder, sim::NullEncoder>}, rig.knob);
  if (s) s = open<HapticDevice>(d, registry, c, {"haptic", false, &makeNullDevice<HapticDevice, sim::NullHaptic>}, rig.haptic);
  if (s) s = open<Display>(d, registry, c, {"display", true, &makeNullDevice<Display, sim::NullDisplay>}, rig.display);
  if (!s) return std::unexpected(s.error());
  return rig;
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
    r.configError = !r.opened && isConfigError(described.error());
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
