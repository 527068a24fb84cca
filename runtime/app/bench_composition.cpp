#include "runtime/app/bench_composition.hpp"

#include <cmath>

#include "runtime/app/command.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/app/run_setup.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/pipeline/haptic_calibration_run.hpp"
#include "sim_devices/register_cameras.hpp"
#ifdef IMP_HAVE_DRIVER_FILE
#include "drivers/file/avi_recovery.hpp"
#endif
#ifdef IMP_HAVE_DRIVER_V4L2
#include "drivers/v4l2/mjpeg_frame.hpp"
#endif
#include "sim_devices/sim_haptic.hpp"

namespace imp::app {
namespace {

// rig.devices.camera through the simulated backends only: the frames must carry truth.
Result<std::unique_ptr<StereoCamera>> openSimCamera(const ParamNode& config,
                                                    std::shared_ptr<const product::ProductModel> product) {
  DeviceRegistry registry;
  sim::registerSimCameras(registry);
  RigContext context;
  provideRigContext(context, config, std::move(product));
  auto node = config.atPath({"rig", "devices", "camera"});
  if (!node) return std::unexpected(node.error());
  return registry.create<StereoCamera>({"camera", **node, context});
}

Status withRun(const ParamNode& config, const std::string& out, const bench::Composition::RunBody& body) {
  auto prepared = prepareRun(config, out);
  if (!prepared) return std::unexpected(prepared.error());
  return body((*prepared)->rig, (*prepared)->options);
}

Status captureScene(const std::string& config, const std::string& out) {
  if (int rc = captureSceneInto(config, out); rc != kExitOk) return fail(ErrorCode::Io, "exit " + std::to_string(rc));
  return {};
}

// The haptic calibration on the sim rig (config/sim/haptic-calibration.yaml: 16 corners
// x 3 samples with 0.5 mm tip noise), scored against the arm's true base pose - ground
// truth that only this scoring reads.
Result<bench::HapticCalibrationScore> scoreHapticCalibration(const std::string& out) {
  auto config = loadConfig(std::string(config::kEmbeddedPrefix) + "sim/haptic-calibration.yaml");
  if (!config) return std::unexpected(config.error());
  auto product = product::ProductModel::parse(*config);
  if (!product) return std::unexpected(product.error());
  auto rig = buildRig(*config, out);
  if (!rig) return std::unexpected(rig.error());
  const auto* arm = rig->context.find<sim::SimHapticFacts>(sim::kSimHapticKey);  // told by the sim arm
  if (arm == nullptr || !arm->trueBase) return fail(ErrorCode::Internal, "bench haptics: the calibration rig's arm knows no true base");
  const Eigen::Isometry3d truth = *arm->trueBase;
  auto outcome = pipeline::runHapticCalibration(*rig, *product->board, {}, 600, [](const std::string&) {}, nullptr);
  if (!outcome) return std::unexpected(outcome.error());
  const Eigen::Isometry3d error = truth.inverse() * outcome->fits.T_board_base;
  const haptics::FitResult& used = outcome->fits.chosen == "affine" ? outcome->fits.affine : outcome->fits.rigid;
  return bench::HapticCalibrationScore{error.translation().norm() * 1e3,
                                       Eigen::AngleAxisd(error.linear()).angle() * 180 / M_PI,
                                       static_cast<int>(used.residualMm.size()), outcome->fits.chosen};
}

}  // namespace

bench::Composition benchComposition() {
  bench::Composition c;
  c.openRig = [](const ParamNode& config, const std::string& out) { return buildRig(config, out); };
  c.openSimCamera = openSimCamera;
  c.headlessGpu = [](const std::string& platform) { return createHeadlessGpu(platform); };
  c.withRun = withRun;
  c.captureScene = captureScene;
  c.scoreHapticCalibration = scoreHapticCalibration;
  return c;
}

faults::FaultParts faultParts() {
  faults::FaultParts p;
  p.withRun = withRun;
#ifdef IMP_HAVE_DRIVER_FILE
  p.recoverAvi = [](const std::string& path) -> Result<std::size_t> {
    auto mended = drivers::recoverAvi(path);
    if (!mended) return std::unexpected(mended.error());
    return mended->frames;
  };
#endif
#ifdef IMP_HAVE_DRIVER_V4L2
  p.decodeMjpeg = [](const std::uint8_t* data, std::size_t bytes, cv::Mat& out) {
    return static_cast<bool>(drivers::decodeMjpegFrame(data, bytes, out, "/dev/video0"));
  };
#endif
  return p;
}

}  // namespace imp::app
