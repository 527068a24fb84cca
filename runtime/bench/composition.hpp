#pragma once
// What a benchmark gets from the composition root (runtime/app/): the parts only it can
// make, because they know the backends (drivers/ and sim_devices/) - the rig a run config
// names, the simulated camera alone, a headless GL context, the haptic loop on the rig's
// device with the time it ticks on, a frame loop prepared as `imp run` prepares it, the
// scene capture. The benchmarks' logic lives here on the stages; the app wires these in.
#include <functional>
#include <memory>
#include <string>

#include "hal/gpu_surface.hpp"
#include "hal/param_tree.hpp"
#include "hal/stereo_camera.hpp"
#include "runtime/core/product/product_model.hpp"
#include "runtime/haptics/haptic_loop.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/rig.hpp"

namespace imp::bench {

// The haptic calibration of the simulated rig scored against the arm's true base
// (bench haptics): the pose error, the points fitted and the method chosen.
struct HapticCalibrationScore {
  double mm = 0, deg = 0;
  int points = 0;
  std::string method;
};

struct Composition {
  // The devices of `config`'s rig.devices, opened (the product model parsed from the
  // config and in the rig's context); outputs under `outDir`.
  std::function<Result<pipeline::Rig>(const ParamNode& config, const std::string& outDir)> openRig;
  // rig.devices.camera of `config` through the simulated backends only, not started.
  std::function<Result<std::unique_ptr<StereoCamera>>(const ParamNode& config,
                                                      std::shared_ptr<const product::ProductModel> product)>
      openSimCamera;
  // A headless OpenGL ES context (render.headless_platform's values).
  std::function<Result<std::unique_ptr<GpuSurface>>(const std::string& platform)> headlessGpu;
  // A frame loop's rig and options prepared from `config` as `imp run` prepares them,
  // handed to `body`; the behaviour model is stopped when it returns.
  using RunBody = std::function<Status(pipeline::Rig& rig, pipeline::LoopOptions& options)>;
  std::function<Status(const ParamNode& config, const std::string& outDir, const RunBody& body)> withRun;
  // `imp capture-scene --config captureConfig --out out`.
  std::function<Status(const std::string& captureConfig, const std::string& out)> captureScene;
  // The haptic calibration on config/sim/haptic-calibration.yaml, scored against the
  // simulated arm's true base pose (ground truth for scoring only).
  std::function<Result<HapticCalibrationScore>(const std::string& outDir)> scoreHapticCalibration;
};

}  // namespace imp::bench
