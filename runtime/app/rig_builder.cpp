#include "runtime/app/rig_builder.hpp"

#include "runtime/common/log.hpp"
#include "sim_devices/null_devices.hpp"
#include "sim_devices/register_cameras.hpp"
#include "sim_devices/register_inputs.hpp"
#ifdef IMP_HAVE_DRIVER_FILE
#include "drivers/file/file_display.hpp"
#endif
#ifdef IMP_HAVE_DRIVER_GPIOD
#include "drivers/gpiod/gpio_devices.hpp"
#endif
#ifdef IMP_HAVE_DRIVER_HIDAPI
#include "drivers/hidapi/hid_devices.hpp"
#endif
#ifdef IMP_HAVE_DRIVER_V4L2
#include "drivers/v4l2/v4l2_stereo_camera.hpp"
#endif
#ifdef IMP_HAVE_DRIVER_EGL
#include "drivers/egl/egl_headless.hpp"
#include "drivers/egl/register_egl.hpp"
#endif

namespace imp::app {
namespace {

struct Slot {
  const char* key;
  bool requiredByDefault;
};
constexpr Slot kCamera{"camera", true}, kSwitch{"switch", false}, kEncoder{"encoder", false},
    kHaptic{"haptic", false}, kDisplay{"display", true};

// Opens one device; an optional one that is absent or fails becomes `nullDevice`.
template <class D>
Result<std::unique_ptr<D>> openDevice(const ParamNode& devices, const ParamNode& config, const DeviceRegistry& registry,
                                      RigContext& context, Slot slot, std::unique_ptr<D> nullDevice) {
  const ParamNode* node = devices.find(slot.key);
  if (node == nullptr) {
    if (slot.requiredByDefault || !nullDevice)
      return devices.error(std::string("missing required device '") + slot.key + "'", ErrorCode::NotFound);
    return nullDevice;
  }
  auto required = node->getOr<bool>("required", slot.requiredByDefault);
  if (!required) return std::unexpected(required.error());
  auto device = registry.create<D>(DeviceRequest{slot.key, *node, config, context});
  if (device) return device;
  if (*required || isConfigError(device.error()) || !nullDevice)
    return withContext(device.error(), node->where() + ": ");
  log::get("rig")->warn("{}: optional device failed to open, using a null device: {}", node->where(),
                        device.error().message);
  return nullDevice;
}

}  // namespace

void registerBackends(DeviceRegistry& registry) {
  sim::registerSimCameras(registry);
  sim::registerSimInputs(registry);
#ifdef IMP_HAVE_DRIVER_EGL
  drivers::registerEglDisplays(registry);
#endif
#ifdef IMP_HAVE_DRIVER_FILE
  drivers::registerFileDisplay(registry);
#endif
#ifdef IMP_HAVE_DRIVER_GPIOD
  drivers::registerGpiodDevices(registry);
#endif
#ifdef IMP_HAVE_DRIVER_HIDAPI
  drivers::registerHidapiDevices(registry);
#endif
#ifdef IMP_HAVE_DRIVER_V4L2
  drivers::registerV4l2Camera(registry);
#endif
}

bool isConfigError(const Error& error) {
  return error.code == ErrorCode::InvalidArgument || error.code == ErrorCode::NotFound;
}

Result<pipeline::Rig> buildRig(const ParamNode& config, const DeviceRegistry& registry, const std::string& outputDir) {
  auto devices = config.atPath({"rig", "devices"});
  if (!devices) return std::unexpected(devices.error());
  if (auto s = (*devices)->checkKeys({"camera", "switch", "encoder", "haptic", "display"}); !s)
    return std::unexpected(s.error());
  pipeline::Rig rig;
  rig.context.outputDir = outputDir;
  const ParamNode& d = **devices;
  auto camera = openDevice<StereoCamera>(d, config, registry, rig.context, kCamera, nullptr);
  if (!camera) return std::unexpected(camera.error());
  rig.camera = std::move(*camera);
  auto glove = openDevice<Switch>(d, config, registry, rig.context, kSwitch, std::make_unique<sim::NullSwitch>("switch"));
  if (!glove) return std::unexpected(glove.error());
  rig.glove = std::move(*glove);
  auto knob = openDevice<Encoder>(d, config, registry, rig.context, kEncoder, std::make_unique<sim::NullEncoder>("encoder"));
  if (!knob) return std::unexpected(knob.error());
  rig.knob = std::move(*knob);
  auto haptic = openDevice<HapticDevice>(d, config, registry, rig.context, kHaptic, std::make_unique<sim::NullHaptic>("haptic"));
  if (!haptic) return std::unexpected(haptic.error());
  rig.haptic = std::move(*haptic);
  auto display = openDevice<Display>(d, config, registry, rig.context, kDisplay, std::make_unique<sim::NullDisplay>("display"));
  if (!display) return std::unexpected(display.error());
  rig.display = std::move(*display);
  return rig;
}

std::vector<DeviceReport> probeDevices(const ParamNode& config, const DeviceRegistry& registry,
                                       const std::string& outputDir) {
  std::vector<DeviceReport> reports;
  auto devices = config.atPath({"rig", "devices"});
  if (!devices) return {{"rig.devices", "", false, true, true, devices.error().message}};
  RigContext context;
  context.outputDir = outputDir;
  for (const auto& [key, node] : (*devices)->members()) {
    DeviceReport r;
    r.key = node.path();
    r.backend = node.getOr<std::string>("backend", "?").value_or("?");
    const bool requiredDefault = key == "camera" || key == "display";
    r.required = node.getOr<bool>("required", requiredDefault).value_or(requiredDefault);
    const DeviceRequest request{key, node, config, context};
    Result<std::string> described = fail(ErrorCode::NotFound, node.where() + ": unknown device '" + key +
                                                                  "' (expected camera, switch, encoder, haptic, display)");
    auto describe = [](auto device) -> Result<std::string> {
      if (!device) return std::unexpected(device.error());
      return (*device)->describe();
    };
    if (key == "camera") described = describe(registry.create<StereoCamera>(request));
    if (key == "switch") described = describe(registry.create<Switch>(request));
    if (key == "encoder") described = describe(registry.create<Encoder>(request));
    if (key == "haptic") described = describe(registry.create<HapticDevice>(request));
    if (key == "display") described = describe(registry.create<Display>(request));
    r.opened = described.has_value();
    r.configError = !r.opened && isConfigError(described.error());
    r.detail = described ? *described : described.error().message;
    reports.push_back(std::move(r));
  }
  return reports;
}

Result<std::unique_ptr<GpuSurface>> createHeadlessGpu(const std::string& platform) {
#ifdef IMP_HAVE_DRIVER_EGL
  auto surface = drivers::createHeadlessSurface(platform);
  if (surface) (*surface)->releaseCurrent();
  return surface;
#else
  return fail(ErrorCode::Unsupported, "this imp was built without the egl driver (IMP_DRIVER_EGL=OFF): no GL context for '" +
                                          platform + "'");
#endif
}

}  // namespace imp::app
