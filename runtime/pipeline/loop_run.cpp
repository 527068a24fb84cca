#include "runtime/pipeline/loop_run.hpp"

#include "hal/ground_truth.hpp"
#include "runtime/pipeline/haptic_to_vhmr.hpp"

namespace imp::pipeline {
namespace {

constexpr TimestampNs kAcquireTimeoutNs = 1'000'000'000;

Status startAll(Rig& rig) {
  for (Device* d : std::initializer_list<Device*>{rig.display.get(), rig.haptic.get(), rig.knob.get(),
                                                  rig.glove.get(), rig.camera.get()})
    if (d != nullptr && d->state() != DeviceState::Running)
      if (auto s = d->start(); !s) return s;
  return {};
}

void stopAll(Rig& rig) {
  for (Device* d : std::initializer_list<Device*>{rig.camera.get(), rig.glove.get(), rig.knob.get(),
                                                  rig.haptic.get(), rig.display.get()})
    if (d != nullptr && d->state() == DeviceState::Running) (void)d->stop();
}

}  // namespace

Result<RunStats> LoopRun::run() {
  if (auto s = setUp(); !s) return std::unexpected(s.error());
  // Devices start last: every stage is built (the hand stage's colour table takes a
  // while), so a real-time camera does not drop its first frames waiting for them.
  if (o_.hooks.keepGoing && !o_.hooks.keepGoing()) {  // stopped while the stages were built
    releaseGpu();
    return stats_;
  }
  if (auto s = startAll(rig_); !s) {
    stopAll(rig_);
    return std::unexpected(s.error());
  }
  if (auto s = startHaptics(); !s) return std::unexpected(s.error());
  runStart_ = monotonicNowNs();
  Status failure;
  while (more()) {
    const TimestampNs frameStart = monotonicNowNs();
    auto lease = rig_.camera->acquire(kAcquireTimeoutNs);
    if (!lease) {
      const CameraVerdict verdict = cameraFailed(lease.error());
      if (verdict == CameraVerdict::Fail) failure = std::unexpected(lease.error());
      if (verdict != CameraVerdict::Retry) break;
      continue;
    }
    if (consecutiveErrors_ > 0) log_->info("camera is back after {} failed acquires", consecutiveErrors_);
    consecutiveErrors_ = 0;
    if (auto s = processFrame(**lease, frameStart); !s) {
      failure = s;
      break;
    }
  }
  finish();
  if (!failure) return std::unexpected(failure.error());
  return stats_;
}

bool LoopRun::more() const {
  return (o_.limits.frames == 0 || stats_.frames < o_.limits.frames) && (!o_.hooks.keepGoing || o_.hooks.keepGoing());
}

LoopRun::CameraVerdict LoopRun::cameraFailed(const Error& error) {
  if (error.code == ErrorCode::NotFound) return CameraVerdict::End;  // a replay ended
  ++stats_.cameraErrors;
  if (consecutiveErrors_++ == 0) log_->warn("{}", error.message);
  if (error.code == ErrorCode::InvalidState || consecutiveErrors_ > o_.limits.maxConsecutiveCameraErrors)
    return CameraVerdict::Fail;
  return CameraVerdict::Retry;
}

Status LoopRun::processFrame(const StereoFrame& frame, TimestampNs frameStart) {
  const TimestampNs acquired = monotonicNowNs();
  timer_.add(StageTimer::Acquire, nsToSeconds(acquired - frameStart) * 1e3);
  if (!firstTimestamp_) firstTimestamp_ = frame.timestampLeft;
  now_.timeS = nsToSeconds(frame.timestampLeft - *firstTimestamp_);
  cpuStages(frame);

  TimestampNs t0 = monotonicNowNs();
  auto out = picture(frame);
  if (!out) return std::unexpected(out.error());
  if (out->drawnOnSurface && stages_.compositor && stages_.compositor->readback()) {
    PresentedFrame meta{{}, {}, monotonicNowNs(), frame.timestampLeft, frame.sequence, stats_.frames, now_.timeS};
    if (auto s = stages_.compositor->readBackDrawn(meta); !s) return s;
  }
  timer_.add(StageTimer::Render, msSince(t0));

  t0 = monotonicNowNs();
  if (auto s = record(frame); !s) return s;
  timer_.add(StageTimer::Record, msSince(t0));

  t0 = monotonicNowNs();
  if (auto s = rig_.display->present(*out); !s) return s;
  const TimestampNs presented = monotonicNowNs();
  if (o_.hooks.onPresented) o_.hooks.onPresented(*out, stats_.frames, now_.timeS);
  handOut(*out, frame, presented);
  timer_.add(StageTimer::Present, nsToSeconds(presented - t0) * 1e3);
  account(frame, frameStart, acquired, presented);
  return {};
}

// The CPU stages, each measured and each asked to fit the budget's remainder.
void LoopRun::cpuStages(const StereoFrame& frame) {
  timer_.startFrame();
  timer_.cpu(StageTimer::Input, [&] { input(); });
  timer_.cpu(StageTimer::Detect, [&] { detect(frame, timer_.cpuMs()); });
  timer_.cpu(StageTimer::Track, [&] { track(frame); });
  timer_.cpu(StageTimer::Hand, [&] { hand(frame, timer_.cpuMs()); });
  timer_.cpu(StageTimer::State, [&] { modelState(); });
  if (annotate_) {
    timer_.cpu(StageTimer::Overlay, [&] {
      now_.annotated = stages_.overlay->process(
          {frame, now_.timeS, now_.detect ? &*now_.detect : nullptr, now_.pose ? &*now_.pose : nullptr, now_.hand,
           rig_.glove && rig_.glove->pressed(), rig_.knob ? rig_.knob->count() : 0,
           stages_.state->hasModel() ? now_.state.line : nullptr});
    });
  }
  stats_.cpuFrameMs.push_back(timer_.cpuMs());
  if (timer_.cpuMs() > stats_.budgetMs) ++stats_.deadlineMisses;
}

void LoopRun::input() {
  now_.switchEvents.clear();
  now_.encoderEvents.clear();
  if (rig_.glove)
    if (auto n = rig_.glove->poll(now_.switchEvents); n) stats_.switchEvents += *n;
  if (rig_.knob)
    if (auto n = rig_.knob->poll(now_.encoderEvents); n) stats_.encoderEvents += *n;
  hapticInput();
  for (const SwitchEvent& e : now_.switchEvents)
    log_->info("glove switch {} (#{})", e.pressed ? "pressed" : "released", e.sequence);
}

// The haptic loop owns the device while it runs: the frame loop only reads its latest
// frame (never waiting), and logs what its servo counted (the servo itself never logs).
void LoopRun::hapticInput() {
  if (!o_.haptics) {
    if (!rig_.haptic) return;
    auto state = rig_.haptic->readState();
    // No haptic loop, no virtual tool: the camouflage gets the device with S = 0.
    if (state && stages_.vhmr) publishToVhmr(vhmr::sampleFromState(*state));
    return;
  }
  now_.haptic = &o_.haptics->latest();
  o_.haptics->reportNews();
  if (stages_.vhmr && now_.haptic->valid) publishToVhmr(sampleFromHapticFrame(*now_.haptic));
}

void LoopRun::publishToVhmr(const vhmr::HapticSample& sample) {
  stages_.vhmr->hapticSlot().back() = sample;
  stages_.vhmr->hapticSlot().publish();
}

Status LoopRun::startHaptics() {
  if (!o_.haptics) return {};
  if (auto s = o_.haptics->start(); !s) {
    releaseGpu();
    stopAll(rig_);
    return s;
  }
  return {};
}

void LoopRun::detect(const StereoFrame& frame, double cpuMs) {
  using S = CostlyStage;
  now_.detect.reset();
  const bool full = policy_.fits(S::DetectFull, cpuMs, {S::Track, S::Hand});
  const bool roi = full || policy_.fits(S::DetectRoi, cpuMs, {S::Track, S::Hand});
  if (!roi) {  // not even the regions fit: the last pose stands this frame
    ++policy_.counts.poseReused;
    policy_.skipped(S::DetectRoi);
    return;
  }
  if (!full) ++policy_.counts.roiOnly;
  const TimestampNs t0 = monotonicNowNs();
  hook("detect");
  tracking::DetectInput in{frame, full, stats_.frames, {nullptr, nullptr}};
  if (now_.pose) in.expected[0] = now_.pose->expected[0], in.expected[1] = now_.pose->expected[1];
  const tracking::DetectOutput& d = now_.detect.emplace(stages_.detect->process(in));
  stats_.tagsDetected += d.tagCount;
  const double ms = msSince(t0);
  if (d.searchedFullFrame) {
    policy_.record(S::DetectFull, ms);
    return;
  }
  policy_.record(S::DetectRoi, ms);
  // What the whole frame would cost at this cost per pixel (an overestimate: the
  // detector's fixed cost per call is scaled too), so full searches resume only when
  // the machine is fast enough for them. The grey conversion does not grow with the area.
  if (!full && d.searchedPixels > 0)
    policy_.predict(S::DetectFull, ms - d.detectorMs + d.detectorMs * static_cast<double>(d.framePixels) /
                                                          static_cast<double>(d.searchedPixels));
}

void LoopRun::track(const StereoFrame& frame) {
  if (!stages_.pose) return;
  const bool nothing = !now_.detect || (now_.detect->tags[0] == nullptr && now_.detect->tags[1] == nullptr);
  if (nothing && now_.pose) return;  // detection skipped: the last pose holds
  const TimestampNs t0 = monotonicNowNs();
  hook("track");
  tracking::PoseInput in;
  if (now_.detect) in.tags[0] = now_.detect->tags[0], in.tags[1] = now_.detect->tags[1];
  in.timestamp = frame.timestampLeft;
  const tracking::TrackingResult& r = *now_.pose.emplace(stages_.pose->process(in)).result;
  ++stats_.trackingModes[static_cast<int>(r.mode)];
  if (!r.lost && frame.truth != nullptr) {  // scoring only: the stages never see the truth
    const Eigen::Isometry3d& truth = frame.truth->left.T_cam_board;
    stats_.poseErrorMm.push_back((r.T_camL_board.translation() - truth.translation()).norm() * 1e3);
    stats_.poseErrorDeg.push_back(Eigen::AngleAxisd(r.T_camL_board.linear().transpose() * truth.linear()).angle() *
                                  180.0 / M_PI);
  }
  if (stages_.poses) stages_.poses->update(&r);
  policy_.record(CostlyStage::Track, msSince(t0));
}

void LoopRun::hand(const StereoFrame& frame, double cpuMs) {
  if (!stages_.hand) return;
  if (now_.hand != nullptr && !policy_.fits(CostlyStage::Hand, cpuMs)) {
    ++policy_.counts.handReused;  // the last frame's mask and hovered control stand
    policy_.skipped(CostlyStage::Hand);
  } else {
    const TimestampNs t0 = monotonicNowNs();
    hook("hand");
    now_.hand = nullptr;
    if (auto h = stages_.hand->process(frame); h) {
      now_.hand = &h->get();
    } else if (stats_.handErrors++ == 0) {
      log_->warn("hand stage: {} (further failures are counted in stats.json)", h.error().message);
    }
    if (now_.hand != nullptr) stats_.fingertipsFound += now_.hand->eyes[0].tip.found + now_.hand->eyes[1].tip.found;
    policy_.record(CostlyStage::Hand, msSince(t0));
  }
  interact();
}

void LoopRun::interact() {
  // A frame the hand stage could not see enables nothing: no press may go to a stale control.
  const product::Control* hovered = now_.hand != nullptr ? now_.hand->hit.control : nullptr;
  now_.events = stages_.events->process({hovered, now_.switchEvents, now_.encoderEvents});
  for (const interaction::InteractionEvent& ev : now_.events) {
    ++stats_.interactionEvents;
    // Degrees, as the model and the wire carry the knob's angle.
    if (ev.type == interaction::InteractionEvent::Type::KnobRotated)
      log_->info("{}({}, {:.1f} deg) #{}", interaction::toString(ev.type), ev.id(), ev.angleRad * 180.0 / M_PI,
                 ev.sequence);
    else
      log_->info("{}({}) #{}", interaction::toString(ev.type), ev.id(), ev.sequence);
  }
}

void LoopRun::modelState() {
  now_.state = stages_.state->process({now_.events, now_.timeS});  // the latest state, never waited for
  if (o_.hooks.onEvents)
    o_.hooks.onEvents({stats_.frames, now_.timeS, now_.events, stages_.state->snapshot(),
                       now_.pose ? now_.pose->result : nullptr, stats_.dropped});
  now_.events = {};
  if (now_.state.refused == 0) return;
  if (stats_.behaviorEventsRefused == 0)
    log_->warn("the behaviour model took no event '{}' (not in prototype.behavior.events, or its queue is full)",
               now_.state.firstRefused->id());
  stats_.behaviorEventsRefused += now_.state.refused;
}

Result<CompositedFrame> LoopRun::picture(const StereoFrame& frame) {
  if (!o_.stages.drawFrames) return CompositedFrame{{}, {}, false, frame.timestampLeft, frame.sequence};
  if (stages_.compositor) return composite(frame);
  return CompositedFrame{now_.annotated[0], now_.annotated[1], false, frame.timestampLeft, frame.sequence};
}

Result<CompositedFrame> LoopRun::composite(const StereoFrame& frame) {
  render::SceneState scene;
  const bool annotated = o_.stages.render.debugOverlay;
  const StereoCalibration& calibration = rig_.camera->calibration();
  const tracking::TrackingResult* pose = now_.pose ? now_.pose->result : nullptr;
  for (int e = 0; e < 2; ++e) {
    render::EyeScene& eye = scene.eyes[e];
    eye.camera = annotated ? now_.annotated[e] : (e == 0 ? frame.left : frame.right);
    if (now_.hand != nullptr) eye.handMask = now_.hand->eyes[e].mask;
    // The filtered tracked pose: steady on screen.
    eye.productVisible = prototype_ != nullptr && pose != nullptr && pose->everTracked;
    if (!eye.productVisible) continue;
    const Eigen::Isometry3d T_camL = now_.pose->shown * prototype_->T_board_prototype;
    eye.T_cam_prototype = e == 0 ? T_camL : Eigen::Isometry3d(calibration.T_camR_camL() * T_camL);
  }
  placeBodies(scene, pose);
  scene.outputs = now_.state.outputs;
  if (now_.hand != nullptr && now_.hand->hit.control != nullptr)
    scene.hoveredControl = static_cast<int>(now_.hand->hit.control - prototype_->controls.data());
  const TimestampNs t0 = monotonicNowNs();
  const bool vhmr = vhmrScene(scene);
  // The camouflage draws the virtual tool itself, with the hand in front over its handle:
  // the haptic bodies' tool (body 0) would be a second one. Plain-video frames keep it.
  if (vhmr && o_.stages.vhmr->tool.present)
    for (render::EyeScene& eye : scene.eyes)
      if (!eye.bodies.empty() && eye.bodies.front().body == 0) eye.bodies = eye.bodies.subspan(1);
  auto out = stages_.compositor->process(scene, frame.timestampLeft, frame.sequence);
  if (vhmr) policy_.record(CostlyStage::Vhmr, msSince(t0));
  return out;
}

// The device erased where the board is tracked, the haptic side has spoken and the
// picture with it fits what is left of the frame; otherwise plain video (6.6.4's
// degraded mode), tried again when the estimate has decayed.
bool LoopRun::vhmrScene(render::SceneState& scene) {
  if (!stages_.vhmr) return false;
  const tracking::TrackingResult* pose = now_.pose ? now_.pose->result : nullptr;
  if (pose == nullptr || pose->lost) return false;
  if (!policy_.fits(CostlyStage::Vhmr, timer_.cpuMs())) {
    ++policy_.counts.vhmrOff;
    policy_.skipped(CostlyStage::Vhmr);
    return false;
  }
  hook("vhmr");
  const std::array<ImageView, 2> hands = {scene.eyes[0].handMask, scene.eyes[1].handMask};
  const std::array<ImageView, 2> cameras = {scene.eyes[0].camera, scene.eyes[1].camera};
  // This frame's pose, not the filtered one shown for the product: the device must be
  // erased where this image has it.
  if (!stages_.vhmr->prepare(pose->T_camL_board, hands, cameras)) return false;
  for (int e = 0; e < 2; ++e) scene.eyes[e].vhmr = stages_.vhmr->eye(e);
  ++stats_.vhmrFrames;
  if (stages_.vhmr->handSeen()) ++stats_.vhmrHandFrames;
  return true;
}

// The virtual tool and objects where the physics has them, seen from the tracked head.
void LoopRun::placeBodies(render::SceneState& scene, const tracking::TrackingResult* pose) {
  if (!stages_.bodies || now_.haptic == nullptr || pose == nullptr || !pose->everTracked) return;
  stages_.bodies->update(*now_.haptic, now_.pose->shown, rig_.camera->calibration().T_camR_camL());
  for (int e = 0; e < 2; ++e) scene.eyes[e].bodies = stages_.bodies->eye(e);
  if (now_.haptic->valid) ++stats_.hapticFramesShown;
}

Status LoopRun::record(const StereoFrame& frame) {
  const bool mono = frame.left.empty() || frame.right.empty();
  if (mono) ++stats_.eyeMissing[frame.left.empty() ? 0 : 1];
  if (o_.hooks.onCameraFrame)
    o_.hooks.onCameraFrame({frame, now_.switchEvents, now_.encoderEvents, rig_.camera->calibration()});
  if (!recorder_) return {};
  // A recording that cannot go on (a full disk) stops with its error; the run goes on.
  if (auto s = recorder_->writeInputs(frame.sequence, now_.switchEvents, now_.encoderEvents); !s)
    return stopRecording(s.error()), Status{};
  if (!mono) {
    if (auto s = recorder_->write(frame); !s) stopRecording(s.error());
    return {};
  }
  if (stats_.eyeMissing[0] + stats_.eyeMissing[1] == 1)
    log_->warn("frames with one camera gone are not recorded (a replay needs both eyes); counted in stats.json");
  return {};
}

void LoopRun::stopRecording(const Error& error) {
  log_->error("recording stopped after {} frames: {}", recorder_->count(), error.message);
  stats_.recordingError = error.message;
  stats_.recordedFrames = recorder_->count();
  recorder_.reset();
}

void LoopRun::account(const StereoFrame& frame, TimestampNs frameStart, TimestampNs acquired, TimestampNs presented) {
  // The camera's timestamp is on this process's monotonic clock unless it lies ahead
  // of the acquire or far behind it (a fast-paced simulation's virtual clock).
  const bool cameraClock = frame.timestampLeft <= acquired && acquired - frame.timestampLeft < 1'000'000'000;
  if (!cameraClock) stats_.latencyFromCameraTimestamp = false;
  stats_.latencyMs.push_back(nsToSeconds(presented - frame.timestampLeft) * 1e3);
  latencyFromAcquireMs_.push_back(nsToSeconds(presented - acquired) * 1e3);
  stats_.dropped = frame.droppedTotal;
  ++stats_.frames;
  const double frameMs = nsToSeconds(presented - frameStart) * 1e3;
  stats_.frameMs.push_back(frameMs);
  if (frameMs - timer_.last(StageTimer::Acquire) > stats_.budgetMs) ++stats_.frameDeadlineMisses;
  if (o_.hooks.progress) o_.hooks.progress(stats_.frames, o_.limits.frames);
  if (o_.hooks.onFrame) o_.hooks.onFrame(stats_, now_.pose ? now_.pose->result : nullptr);
}

// The frame's pixels to onPresentedFrame: this frame's own when they are in memory, else
// the oldest finished read-back (never waited for).
void LoopRun::handOut(const CompositedFrame& out, const StereoFrame& frame, TimestampNs presented) {
  if (!o_.hooks.onPresentedFrame) return;
  render::FrameReadback* readback = stages_.compositor ? stages_.compositor->readback() : nullptr;
  if (!out.drawnOnSurface) {
    if (out.left.empty()) return;
    o_.hooks.onPresentedFrame({out.left, out.right, presented, frame.timestampLeft, frame.sequence, stats_.frames,
                               now_.timeS});
    return;
  }
  if (readback == nullptr) return;
  auto ready = readback->collect();
  const std::uint64_t lost = readback->stats().dropped;
  if (!ready) return;
  ready->lostBefore = lost - readbackLost_;
  readbackLost_ = lost;
  o_.hooks.onPresentedFrame(*ready);
  readback->release();
}

// The run is over: the copies still in flight are waited for and handed out, so that the
// last frames shown are recorded too.
void LoopRun::drainReadback() {
  render::FrameReadback* readback = stages_.compositor ? stages_.compositor->readback() : nullptr;
  if (readback == nullptr || !o_.hooks.onPresentedFrame) return;
  while (auto ready = readback->collect(true)) {
    ready->lostBefore = readback->stats().dropped - readbackLost_;
    readbackLost_ = readback->stats().dropped;
    o_.hooks.onPresentedFrame(*ready);
    readback->release();
  }
}

void LoopRun::releaseGpu() {
  stages_.vhmr.reset();  // its IBR's GL objects, while the context is still current
  stages_.compositor.reset();
  if (surface_ != nullptr) surface_->releaseCurrent();
}

void LoopRun::finish() {
  stats_.durationS = nsToSeconds(monotonicNowNs() - runStart_);
  if (recorder_) stats_.recordedFrames = recorder_->count();
  stats_.behaviorEventsSent = stages_.state->sent();
  if (o_.behavior) {
    const behavior::Health health = o_.behavior->health();
    const behavior::BehaviorStats b = o_.behavior->stats();
    const auto& section = prototype_ != nullptr ? prototype_->behavior : std::nullopt;
    stats_.behavior = {section ? section->kind : std::string("?"), behavior::toString(health.state), health.reason,
                       b.steps, b.connections, b.framesRejected, b.framesImplausible};
  }
  stats_.degraded = policy_.counts;
  // One origin for the whole run: the camera's clock only if every frame's timestamp was on ours.
  if (!stats_.latencyFromCameraTimestamp) stats_.latencyMs = std::move(latencyFromAcquireMs_);
  if (stages_.events) stats_.pressesWithoutControl = stages_.events->stats().pressesWithoutControl;
  drainReadback();
  releaseGpu();
  if (o_.haptics) {  // before the devices: the servo must not command a stopped device
    o_.haptics->stop();
    stats_.haptics = o_.haptics->stats();
  }
  stopAll(rig_);
}

}  // namespace imp::pipeline
