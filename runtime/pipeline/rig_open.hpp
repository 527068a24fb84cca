#pragma once
// Opens the devices a run config names under `rig.devices:`, through a registry the
// composition root filled (drivers/ and sim_devices/ register there; this file knows
// neither). Every backend gets its own config node and the rig's context: the product model
// (under product::kRigContextKey), then what the caller's `fill` adds (the simulator's
// scenario). An optional device that is absent or fails to open becomes the registry's
// `null` backend.
#include <functional>
#include <memory>
#include <string>

#include "hal/param_tree.hpp"
#include "hal/registry.hpp"
#include "runtime/core/product/product_model.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/rig.hpp"

namespace imp::pipeline {

using FillRigContext = std::function<void(RigContext& context)>;

Result<Rig> openRig(const ParamNode& config, std::shared_ptr<const product::ProductModel> product,
                    const DeviceRegistry& registry, const std::string& outputDir, const FillRigContext& fill = {});

// A headless GL context (render.headless_platform, render.headless_device), released from
// the calling thread so that the frame loop's thread can take it.
using HeadlessGpuFactory =
    std::function<Result<std::unique_ptr<GpuSurface>>(const std::string& platform, const std::string& device)>;

// One into `rig.headlessGpu` when the compositor will run and the display has no GPU
// surface of its own; without one (no EGL) a warning, and frames get the CPU overlay.
void prepareGpu(const LoopOptions& options, Rig& rig, const HeadlessGpuFactory& makeGpu);

// True when the error is about the config itself (unknown key/backend, bad value), not
// the device: an optional device's config error still fails the rig.
bool isConfigError(const Error& error);

}  // namespace imp::pipeline
