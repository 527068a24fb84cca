#include "runtime/pipeline/rig_open.hpp"

#include "runtime/core/log.hpp"

namespace imp::pipeline {
namespace {

// One device slot of a rig: its key, whether a rig must have it, and whether an optional
// one falls back to the null backend.
struct Slot {
  const char* key;
  bool requiredByDefault;
  bool nullable;
};

// The registry's null device for `slot` (its factories ignore the node but for `backend`).
template <class D>
Result<std::unique_ptr<D>> nullDevice(const DeviceRegistry& registry, RigContext& context, const Slot& slot) {
  ParamNode node = ParamNode::map("", 0, std::string("rig.devices.") + slot.key);
  node.set("backend", ParamNode::null("", 0, node.path() + ".backend"));
  return registry.create<D>(DeviceRequest{slot.key, node, context});
}

// Opens one device; an optional one that is absent or fails becomes its null device.
template <class D>
Result<std::unique_ptr<D>> openDevice(const ParamNode& devices, const DeviceRegistry& registry, RigContext& context,
                                      const Slot& slot) {
  const ParamNode* node = devices.find(slot.key);
  if (node == nullptr) {
    if (slot.requiredByDefault || !slot.nullable)
      return devices.error(std::string("missing required device '") + slot.key + "'", ErrorCode::NotFound);
    return nullDevice<D>(registry, context, slot);
  }
  auto required = node->getOr<bool>("required", slot.requiredByDefault);
  if (!required) return std::unexpected(required.error());
  auto device = registry.create<D>(DeviceRequest{slot.key, *node, context});
  if (device) return device;
  if (*required || isConfigError(device.error()) || !slot.nullable) return withContext(device.error(), node->where() + ": ");
  log::get("rig")->warn("{}: optional device failed to open, using a null device: {}", node->where(),
                        device.error().message);
  return nullDevice<D>(registry, context, slot);
}

template <class D>
Status open(const ParamNode& devices, const DeviceRegistry& registry, RigContext& context, const Slot& slot,
            std::unique_ptr<D>& into) {
  auto device = openDevice<D>(devices, registry, context, slot);
  if (!device) return std::unexpected(device.error());
  into = std::move(*device);
  return {};
}

}  // namespace

bool isConfigError(const Error& error) {
  return error.code == ErrorCode::InvalidArgument || error.code == ErrorCode::NotFound;
}

Result<Rig> openRig(const ParamNode& config, std::shared_ptr<const product::ProductModel> product,
                    const DeviceRegistry& registry, const std::string& outputDir, const FillRigContext& fill) {
  auto devices = config.atPath({"rig", "devices"});
  if (!devices) return std::unexpected(devices.error());
  const ParamNode& d = **devices;
  if (auto s = d.checkKeys({"camera", "switch", "encoder", "haptic", "display"}); !s) return std::unexpected(s.error());
  Rig rig;
  rig.context.outputDir = outputDir;
  if (product) rig.context.provide<product::ProductModel>(product::kRigContextKey, std::move(product));
  if (fill) fill(rig.context);
  RigContext& c = rig.context;
  Status s = open<StereoCamera>(d, registry, c, {"camera", true, false}, rig.camera);
  if (s) s = open<Switch>(d, registry, c, {"switch", false, true}, rig.glove);
  if (s) s = open<Encoder>(d, registry, c, {"encoder", false, true}, rig.knob);
  if (s) s = open<HapticDevice>(d, registry, c, {"haptic", false, true}, rig.haptic);
  if (s) s = open<Display>(d, registry, c, {"display", true, true}, rig.display);
  if (!s) return std::unexpected(s.error());
  return rig;
}

void prepareGpu(const LoopOptions& options, Rig& rig, const HeadlessGpuFactory& makeGpu) {
  const render::RenderConfig& render = options.stages.render;
  if (!render.enabled || !options.product || (!options.product->prototype && !options.stages.vhmr)) return;
  if (rig.display && rig.display->gpuSurface() != nullptr) return;
  auto gpu = makeGpu(render.headlessPlatform, render.headlessDevice);
  if (!gpu) {
    log::get("render")->warn("no GL context ({}); frames get the CPU overlay instead of the compositor",
                             gpu.error().message);
    return;
  }
  rig.headlessGpu = std::move(*gpu);
}

}  // namespace imp::pipeline
