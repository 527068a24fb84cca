// Building a run's stages from its options, once, before any device starts: what
// runs follows from what the product model, the settings and the rig provide.
#include "runtime/pipeline/loop_run.hpp"

namespace imp::pipeline {

Status LoopRun::setUp() {
  if (!rig_.camera || !rig_.display) return fail(ErrorCode::InvalidArgument, "the rig needs a camera and a display");
  const StereoCalibration& calibration = rig_.camera->calibration();
  const product::ProductModel* product = o_.product.get();
  prototype_ = product != nullptr && product->prototype ? &*product->prototype : nullptr;
  auto detect = tracking::DetectStage::create(o_.stages.tracking);
  if (!detect) return std::unexpected(detect.error());
  stages_.detect.emplace(std::move(*detect));
  if (!o_.stages.recordDir.empty()) {
    auto r = Recorder::open(o_.stages.recordDir, calibration);
    if (!r) return std::unexpected(r.error());
    recorder_.emplace(std::move(*r));
  }
  if (product != nullptr && product->board) {  // Fig. 3.1: the board's pose, stereo or mono
    stages_.pose.emplace(*product->board, calibration, o_.stages.tracking);
    if (prototype_ != nullptr) stages_.poses.emplace(prototype_->T_board_prototype, calibration.T_camR_camL());
  }
  if (prototype_ != nullptr && o_.stages.hand && stages_.poses) {
    stages_.hand.emplace(*o_.stages.hand, *prototype_, calibration, *stages_.poses);
    stages_.events.emplace(*prototype_, rig_.knob ? rig_.knob->info().countsPerRevolution : 0);
  }
  stages_.state.emplace(o_.behavior, prototype_);
  const double fps = rig_.camera->mode().fps;
  const double budget = o_.limits.budgetMs;
  stats_.budgetMs = budget > 0 ? budget : (fps > 0 ? 1000.0 / fps : 1000.0 / 30);
  policy_ = DegradePolicy(stats_.budgetMs, o_.limits.degrade);
  stats_.renderer = o_.stages.drawFrames ? "cpu overlay" : "none";
  const render::RenderConfig& render = o_.stages.render;
  if (o_.stages.drawFrames && render.enabled && (prototype_ != nullptr || o_.stages.vhmr) && rig_.gpu() != nullptr)
    if (auto s = setUpCompositor(); !s) return s;
  annotate_ = o_.stages.drawFrames && (!stages_.compositor || render.debugOverlay);
  if (annotate_) stages_.overlay.emplace(calibration);
  // Reserved up front for a run of known length (at most ~1M frames: longer runs grow).
  const std::size_t reserve = o_.limits.frames > 0 ? std::min<std::uint64_t>(o_.limits.frames, 1u << 20) : 1024;
  timer_.bind(stats_, reserve);
  for (auto* v : {&stats_.frameMs, &stats_.cpuFrameMs, &stats_.latencyMs, &stats_.poseErrorMm, &stats_.poseErrorDeg,
                  &latencyFromAcquireMs_})
    v->reserve(reserve);
  now_.switchEvents.reserve(64);
  now_.encoderEvents.reserve(256);
  return {};
}

// Compositing on the display's own GPU surface (drawn in place), else on the rig's
// headless one (drawn offscreen and read back).
Status LoopRun::setUpCompositor() {
  GpuSurface* own = rig_.display->gpuSurface();
  surface_ = rig_.gpu();
  static const product::Prototype none;  // VHMR on a desk without a prototype: nothing virtual but the tool
  auto compositor = render::Compositor::create(*surface_, own != nullptr, rig_.camera->calibration(),
                                               prototype_ != nullptr ? *prototype_ : none, o_.stages.render.compositor);
  if (!compositor) return std::unexpected(compositor.error());
  stages_.compositor = std::move(*compositor);
  if (own != nullptr && o_.hooks.onPresentedFrame)
    if (auto s = stages_.compositor->enableReadback(o_.stages.presentedFrameScale); !s) return s;
  if (o_.stages.vhmr) {
    if (!stages_.pose) return fail(ErrorCode::InvalidArgument, "vhmr: the device is erased at the tracked board's pose: the config needs `board:`");
    auto vhmr = VhmrStage::create(*o_.stages.vhmr, rig_.camera->calibration(), *stages_.compositor);
    if (!vhmr) return std::unexpected(vhmr.error());
    stages_.vhmr = std::move(*vhmr);
    // A desk without a prototype has no hand stage (nothing to point at), but the hand
    // holding the stylus is moved by S all the same: the stage finds H itself.
    if (!stages_.hand) stages_.vhmr->segmentHands(o_.stages.handKey);
    log_->info("vhmr: {} captured images from {}; the device is erased while the frame allows", stages_.vhmr->images(),
               o_.stages.vhmr->dataset);
  }
  stats_.renderer = surface_->describe();
  if (o_.haptics) {
    auto meshes = HapticBodies::meshes(o_.haptics->config().scene);
    if (!meshes) return std::unexpected(meshes.error());
    if (auto s = stages_.compositor->setBodies(*meshes); !s) return s;
    stages_.bodies.emplace();
  }
  if (stages_.state->hasModel() && !stages_.state->missingOutputs().empty())
    log_->warn("the behaviour model publishes no '{}' that the prototype's outputs show; drawn blank",
               stages_.state->missingOutputs().front());
  return {};
}

}  // namespace imp::pipeline
