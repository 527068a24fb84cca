#include "runtime/pipeline/frame_loop.hpp"

#include <opencv2/imgproc.hpp>
#include <optional>

#include "hal/ground_truth.hpp"
#include "runtime/common/image_mat.hpp"
#include "runtime/common/log.hpp"
#include "runtime/interaction/interaction.hpp"
#include "runtime/pipeline/behavior_bridge.hpp"
#include "runtime/pipeline/overlay.hpp"
#include "runtime/pipeline/recorder.hpp"
#include "runtime/pipeline/tracked_pose_source.hpp"
#include "runtime/render/compositor.hpp"
#include "runtime/tracking/pose_filter.hpp"
#include "runtime/tracking/roi_tag_detector.hpp"

namespace imp::pipeline {
namespace {

constexpr TimestampNs kAcquireTimeoutNs = 1'000'000'000;

double msSince(TimestampNs t0) { return nsToSeconds(monotonicNowNs() - t0) * 1e3; }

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

// Per-eye working images, allocated once.
struct EyeWork {
  cv::Mat gray;
  cv::Mat composed;
};

}  // namespace

// One run's state, so that each stage is a short method and the loop reads as the order.
class LoopRun {
 public:
  LoopRun(Rig& rig, const LoopOptions& options) : rig_(rig), o_(options), policy_(0, options.degrade) {}
  Result<RunStats> run();

 private:
  Status setUp();
  void hook(const char* stage) const {
    if (o_.stageHook) o_.stageHook(stage);
  }
  void input();
  void detect(const StereoFrame& frame, double cpuMs);
  void track(const StereoFrame& frame);
  void hand(const StereoFrame& frame, double cpuMs);
  void modelState(const StereoFrame& frame);
  void overlay(const StereoFrame& frame);
  Result<CompositedFrame> composite(const StereoFrame& frame);
  std::vector<double>& stage(const char* name);

  Rig& rig_;
  const LoopOptions& o_;
  std::shared_ptr<spdlog::logger> log_ = log::get("pipeline");
  RunStats stats_;
  DegradePolicy policy_;
  std::unique_ptr<tracking::RoiTagDetector> detectors_[2];
  std::optional<Recorder> recorder_;
  std::optional<tracking::StereoTracker> tracker_;
  std::optional<tracking::PoseFilter> poseFilter_;
  Eigen::Isometry3d shownPose_ = Eigen::Isometry3d::Identity();  // filtered when the filter is on
  std::optional<interaction::HandStage> hand_;
  std::optional<interaction::Interaction> events_;
  std::optional<BehaviorBridge> bridge_;
  std::optional<TrackedPoseSource> trackedPoses_;
  interaction::PoseSource* poses_ = nullptr;
  std::unique_ptr<render::Compositor> compositor_;
  GpuSurface* surface_ = nullptr;
  std::optional<render::OutputMapper> outputMapper_;
  render::OutputState outputs_;
  std::vector<SwitchEvent> switchEvents_;
  std::vector<EncoderEvent> encoderEvents_;
  EyeWork eyes_[2];
  const std::vector<tracking::TagDetection>* detected_[2] = {nullptr, nullptr};
  std::vector<tracking::TagDetection> expected_[2];  // the board's tags where the last pose puts them
  const tracking::TrackingResult* pose_ = nullptr;
  const interaction::HandOutput* handOut_ = nullptr;
  const std::string* behaviorLine_ = nullptr;
  TimestampNs runStart_ = 0;
};

std::vector<double>& LoopRun::stage(const char* name) {
  auto& v = stats_.stageMs[name];
  v.reserve(o_.frames > 0 ? o_.frames : 1024);
  return v;
}

Status LoopRun::setUp() {
  if (!rig_.camera || !rig_.display) return fail(ErrorCode::InvalidArgument, "the rig needs a camera and a display");
  const tracking::TrackingConfig& tc = o_.tracking;
  for (int e = 0; e < 2; ++e) {  // one ROI-tracking detector per eye: each follows its own images
    tracking::RoiSettings roi = tc.roi;
    roi.fullFramePhase = e * roi.fullFrameEvery / 2;  // the eyes' periodic full searches half a period apart
    auto made = tracking::RoiTagDetector::create(tc.detector, roi);
    if (!made) return std::unexpected(made.error());
    detectors_[e] = std::move(*made);
  }
  if (!o_.recordDir.empty()) {
    auto r = Recorder::open(o_.recordDir, rig_.camera->calibration());
    if (!r) return std::unexpected(r.error());
    recorder_.emplace(std::move(*r));
  }
  const StereoCalibration& calibration = rig_.camera->calibration();
  if (o_.board) tracker_.emplace(*o_.board, calibration, tc.tracker);
  poseFilter_.emplace(tc.filter);
  if (o_.behavior) bridge_.emplace(*o_.behavior);
  if (o_.prototype && tracker_) trackedPoses_.emplace(o_.prototype->T_board_prototype, calibration.T_camR_camL());
  poses_ = o_.poses ? o_.poses : (trackedPoses_ ? &*trackedPoses_ : nullptr);
  if (o_.prototype && o_.hand && poses_) {
    hand_.emplace(*o_.hand, *o_.prototype, calibration, *poses_);
    events_.emplace(*o_.prototype, rig_.knob ? rig_.knob->info().countsPerRevolution : 0);
  }
  const double fps = rig_.camera->mode().fps;
  stats_.budgetMs = o_.budgetMs > 0 ? o_.budgetMs : (fps > 0 ? 1000.0 / fps : 1000.0 / 30);
  policy_ = DegradePolicy(stats_.budgetMs, o_.degrade);
  stats_.renderer = o_.drawFrames ? "cpu overlay" : "none";
  GpuSurface* own = rig_.display->gpuSurface();
  surface_ = own != nullptr ? own : o_.gpu;
  if (o_.drawFrames && o_.render != nullptr && o_.render->enabled && surface_ != nullptr && o_.prototype != nullptr) {
    auto compositor = render::Compositor::create(*surface_, own != nullptr, calibration, *o_.prototype, o_.render->compositor);
    if (!compositor) return std::unexpected(compositor.error());
    compositor_ = std::move(*compositor);
    stats_.renderer = surface_->describe();
    outputMapper_.emplace(o_.prototype->outputs, o_.behavior ? o_.behavior->stateNames() : std::vector<std::string>{});
    outputMapper_->blank(outputs_);
    if (o_.behavior && !outputMapper_->missing().empty())
      log_->warn("the behaviour model publishes no '{}' that the prototype's outputs show; drawn blank",
                 outputMapper_->missing().front());
  }
  switchEvents_.reserve(64);
  encoderEvents_.reserve(256);
  return {};
}

void LoopRun::input() {
  switchEvents_.clear();
  encoderEvents_.clear();
  if (rig_.glove)
    if (auto n = rig_.glove->poll(switchEvents_); n) stats_.switchEvents += *n;
  if (rig_.knob)
    if (auto n = rig_.knob->poll(encoderEvents_); n) stats_.encoderEvents += *n;
  if (rig_.haptic) (void)rig_.haptic->readState();
  for (const SwitchEvent& e : switchEvents_)
    log_->info("glove switch {} (#{})", e.pressed ? "pressed" : "released", e.sequence);
}

void LoopRun::detect(const StereoFrame& frame, double cpuMs) {
  using S = CostlyStage;
  detected_[0] = detected_[1] = nullptr;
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
  const std::uint64_t fullBefore = detectors_[0]->stats().fullFrames + detectors_[1]->stats().fullFrames;
  const ImageView* images[2] = {&frame.left, &frame.right};
  std::size_t searched = 0, pixels = 0;
  double detectorMs = 0;  // the tag search alone: the grey conversion does not grow with the area searched
  for (int e = 0; e < 2; ++e) {
    if (images[e]->empty()) continue;  // that eye's camera is gone: the tracker goes mono on the other
    cv::cvtColor(toMat(*images[e]), eyes_[e].gray, cv::COLOR_BGR2GRAY);
    // Degraded, the eyes take turns at scanning a tile: half the cost, new tags a frame later.
    const bool tile = stats_.frames % 2 == static_cast<std::uint64_t>(e) || images[1 - e]->empty();
    const TimestampNs d0 = monotonicNowNs();
    if (tracker_) tracker_->predictTags(e, expected_[e]);
    if (auto d = detectors_[e]->detect(toView(eyes_[e].gray, PixelFormat::Gray8), full, tile, expected_[e]); d) {
      detected_[e] = *d;
      stats_.tagsDetected += (*d)->size();
    }
    detectorMs += msSince(d0);
    searched += detectors_[e]->searchedPixels();
    pixels += static_cast<std::size_t>(images[e]->width) * static_cast<std::size_t>(images[e]->height);
  }
  const double ms = msSince(t0);
  if (detectors_[0]->stats().fullFrames + detectors_[1]->stats().fullFrames > fullBefore) {
    policy_.record(S::DetectFull, ms);
  } else {
    policy_.record(S::DetectRoi, ms);
    // What the whole frame would cost at this cost per pixel (an overestimate: the
    // detector's fixed cost per call is scaled too), so full searches resume only
    // when the machine is fast enough for them.
    if (!full && searched > 0)
      policy_.predict(S::DetectFull, ms - detectorMs + detectorMs * static_cast<double>(pixels) / static_cast<double>(searched));
  }
}

void LoopRun::track(const StereoFrame& frame) {
  if (!tracker_) return;
  if (detected_[0] == nullptr && detected_[1] == nullptr && pose_ != nullptr) return;  // detection skipped: hold
  const TimestampNs t0 = monotonicNowNs();
  hook("track");
  static const std::vector<tracking::TagDetection> none;
  pose_ = &tracker_->track(detected_[0] ? *detected_[0] : none, detected_[1] ? *detected_[1] : none);
  ++stats_.trackingModes[static_cast<int>(pose_->mode)];
  if (!pose_->lost) shownPose_ = poseFilter_->filter(pose_->T_camL_board, frame.timestampLeft);
  if (!pose_->lost && frame.truth != nullptr) {
    const Eigen::Isometry3d& truth = frame.truth->left.T_cam_board;
    stats_.poseErrorMm.push_back((pose_->T_camL_board.translation() - truth.translation()).norm() * 1e3);
    stats_.poseErrorDeg.push_back(
        Eigen::AngleAxisd(pose_->T_camL_board.linear().transpose() * truth.linear()).angle() * 180.0 / M_PI);
  }
  if (trackedPoses_) trackedPoses_->update(pose_);
  policy_.record(CostlyStage::Track, msSince(t0));
}

void LoopRun::hand(const StereoFrame& frame, double cpuMs) {
  if (!hand_) return;
  if (handOut_ != nullptr && !policy_.fits(CostlyStage::Hand, cpuMs)) {
    ++policy_.counts.handReused;  // the last frame's mask and hovered control stand
    policy_.skipped(CostlyStage::Hand);
  } else {
    const TimestampNs t0 = monotonicNowNs();
    hook("hand");
    handOut_ = nullptr;
    if (auto h = hand_->process(frame); h) {
      handOut_ = &h->get();
    } else if (stats_.handErrors++ == 0) {
      log_->warn("hand stage: {} (further failures are counted in stats.json)", h.error().message);
    }
    if (handOut_ != nullptr) stats_.fingertipsFound += handOut_->eyes[0].tip.found + handOut_->eyes[1].tip.found;
    policy_.record(CostlyStage::Hand, msSince(t0));
  }
  // A frame the stage could not see enables nothing: no press may go to a stale control.
  events_->setHovered(handOut_ != nullptr ? handOut_->hit.control : nullptr);
  for (const SwitchEvent& e : switchEvents_) events_->onSwitch(e);
  for (const EncoderEvent& e : encoderEvents_) events_->onEncoder(e);
  interaction::InteractionEvent ev;
  while (events_->events().tryPop(ev)) {
    ++stats_.interactionEvents;
    log_->info("{}({}{}) #{}", interaction::toString(ev.type), ev.id(),
               ev.type == interaction::InteractionEvent::Type::KnobRotated ? ", " + std::to_string(ev.angleRad) : "",
               ev.sequence);
    if (bridge_ && !bridge_->forward(ev) && stats_.behaviorEventsRefused++ == 0)
      log_->warn("the behaviour model took no event '{}' (not in prototype.behavior.events, or its queue is full)", ev.id());
  }
}

void LoopRun::modelState(const StereoFrame& frame) {
  static const std::string kNoModel;
  behaviorLine_ = bridge_ ? &bridge_->refresh() : &kNoModel;  // the latest state, never waited for
  if (outputMapper_ && bridge_) {
    const double t = frame.truth != nullptr ? frame.truth->simTimeS : nsToSeconds(frame.timestampLeft - runStart_);
    outputMapper_->map(bridge_->state(), t, outputs_);
  }
}

void LoopRun::overlay(const StereoFrame& frame) {
  const ImageView* images[2] = {&frame.left, &frame.right};
  const CameraIntrinsics& size = rig_.camera->calibration().left;
  for (int e = 0; e < 2; ++e) {
    if (images[e]->empty())  // a gone camera's eye is drawn black, with what is known drawn on it
      eyes_[e].composed.create(size.height, size.width, CV_8UC3), eyes_[e].composed.setTo(cv::Scalar::all(0));
    else
      toMat(*images[e]).copyTo(eyes_[e].composed);
    OverlayInfo info;
    info.tags = detected_[e];
    info.eye = e == 0 ? "left" : "right";
    info.timeS = nsToSeconds(frame.timestampLeft - runStart_);
    if (frame.truth != nullptr) {
      info.truth = e == 0 ? &frame.truth->left : &frame.truth->right;
      info.hoveredControl = frame.truth->hoveredControl;
      info.timeS = frame.truth->simTimeS;
    }
    info.switchPressed = rig_.glove && rig_.glove->pressed();
    info.knobCount = rig_.knob ? rig_.knob->count() : 0;
    if (pose_ != nullptr && pose_->everTracked) {
      info.trackingMode = tracking::toString(pose_->mode);
      info.poseHeld = pose_->lost;
      info.T_cam_board = e == 0 ? shownPose_ : rig_.camera->calibration().T_camR_camL() * shownPose_;
      info.intrinsics = e == 0 ? &rig_.camera->calibration().left : &rig_.camera->calibration().right;
    }
    if (handOut_ != nullptr) {
      info.tipFound = handOut_->eyes[e].tip.found;
      info.tipPx = handOut_->eyes[e].tip.px;
      if (e == 0 && handOut_->hit.control != nullptr) info.pointedControl = handOut_->hit.control->id;
    }
    if (bridge_) info.behaviorLine = *behaviorLine_;
    drawOverlay(eyes_[e].composed, info);
  }
}

Result<CompositedFrame> LoopRun::composite(const StereoFrame& frame) {
  render::SceneState scene;
  const bool annotated = o_.render->debugOverlay;
  for (int e = 0; e < 2; ++e) {
    render::EyeScene& eye = scene.eyes[e];
    eye.camera = annotated ? toView(eyes_[e].composed, PixelFormat::Bgr8) : (e == 0 ? frame.left : frame.right);
    if (handOut_ != nullptr) eye.handMask = handOut_->eyes[e].mask;
    // The filtered tracked pose (steady on screen); the pose source's otherwise (the sim's truth).
    std::optional<Eigen::Isometry3d> T;
    if (tracker_ && pose_ != nullptr && pose_->everTracked) {
      const Eigen::Isometry3d T_camL = shownPose_ * o_.prototype->T_board_prototype;
      T = e == 0 ? T_camL : Eigen::Isometry3d(rig_.camera->calibration().T_camR_camL() * T_camL);
    } else if (poses_ != nullptr) {
      T = poses_->cameraFromPrototype(frame, e);
    }
    eye.productVisible = T.has_value();
    if (T) eye.T_cam_prototype = *T;
  }
  scene.outputs = &outputs_;
  if (handOut_ != nullptr && handOut_->hit.control != nullptr)
    scene.hoveredControl = static_cast<int>(handOut_->hit.control - o_.prototype->controls.data());
  return compositor_->compose(scene, frame.timestampLeft, frame.sequence);
}

Result<RunStats> LoopRun::run() {
  if (auto s = setUp(); !s) return std::unexpected(s.error());
  auto& acquireMs = stage("acquire");
  auto& inputMs = stage("input");
  auto& detectMs = stage("detect");
  auto& trackMs = stage("track");
  auto& handMs = stage("hand");
  auto& stateMs = stage("state");
  auto& overlayMs = stage("overlay");
  auto& renderMs = stage("render");
  auto& recordMs = stage("record");
  auto& presentMs = stage("present");
  for (auto* v : {&stats_.frameMs, &stats_.cpuFrameMs, &stats_.latencyMs, &stats_.poseErrorMm, &stats_.poseErrorDeg})
    v->reserve(o_.frames > 0 ? o_.frames : 1024);
  std::vector<double> latencyFromAcquireMs;
  latencyFromAcquireMs.reserve(o_.frames > 0 ? o_.frames : 1024);
  int consecutiveErrors = 0;
  // Devices start last: every stage is built (the hand stage's colour table takes a
  // while), so a real-time camera does not drop its first frames waiting for them.
  if (o_.keepGoing && !o_.keepGoing()) {  // stopped while the stages were built
    compositor_.reset();
    if (surface_ != nullptr) surface_->releaseCurrent();
    return stats_;
  }
  if (auto s = startAll(rig_); !s) {
    stopAll(rig_);
    return std::unexpected(s.error());
  }
  runStart_ = monotonicNowNs();
  Status failure;
  const bool annotate = o_.drawFrames && (!compositor_ || o_.render->debugOverlay);

  while ((o_.frames == 0 || stats_.frames < o_.frames) && (!o_.keepGoing || o_.keepGoing())) {
    const TimestampNs frameStart = monotonicNowNs();
    auto lease = rig_.camera->acquire(kAcquireTimeoutNs);
    if (!lease) {
      if (lease.error().code == ErrorCode::NotFound) break;  // a replay ended
      ++stats_.cameraErrors;
      if (consecutiveErrors++ == 0) log_->warn("{}", lease.error().message);
      if (lease.error().code == ErrorCode::InvalidState || consecutiveErrors > o_.maxConsecutiveCameraErrors) {
        failure = std::unexpected(lease.error());
        break;
      }
      continue;
    }
    if (consecutiveErrors > 0) log_->info("camera is back after {} failed acquires", consecutiveErrors);
    consecutiveErrors = 0;
    const StereoFrame& frame = **lease;
    const TimestampNs acquired = monotonicNowNs();
    acquireMs.push_back(msSince(frameStart));

    // The CPU stages, each measured and each asked to fit the budget's remainder.
    double cpuMs = 0;
    auto timed = [&](std::vector<double>& samples, auto&& body) {
      const TimestampNs t0 = monotonicNowNs();
      body();
      const double ms = msSince(t0);
      samples.push_back(ms);
      cpuMs += ms;
    };
    timed(inputMs, [&] { input(); });
    timed(detectMs, [&] { detect(frame, cpuMs); });
    timed(trackMs, [&] { track(frame); });
    timed(handMs, [&] { hand(frame, cpuMs); });
    timed(stateMs, [&] { modelState(frame); });
    if (annotate) timed(overlayMs, [&] { overlay(frame); });
    stats_.cpuFrameMs.push_back(cpuMs);
    if (cpuMs > stats_.budgetMs) ++stats_.deadlineMisses;

    TimestampNs t0 = monotonicNowNs();
    CompositedFrame out{};
    if (!o_.drawFrames) {
      out = CompositedFrame{{}, {}, false, frame.timestampLeft, frame.sequence};
    } else if (compositor_) {
      auto composed = composite(frame);
      if (!composed) {
        failure = std::unexpected(composed.error());
        break;
      }
      out = *composed;
    } else {
      out = CompositedFrame{toView(eyes_[0].composed, PixelFormat::Bgr8), toView(eyes_[1].composed, PixelFormat::Bgr8),
                            false, frame.timestampLeft, frame.sequence};
    }
    renderMs.push_back(msSince(t0));

    t0 = monotonicNowNs();
    const bool mono = frame.left.empty() || frame.right.empty();
    if (mono) ++stats_.eyeMissing[frame.left.empty() ? 0 : 1];
    if (recorder_ && mono && stats_.eyeMissing[0] + stats_.eyeMissing[1] == 1)
      log_->warn("frames with one camera gone are not recorded (a replay needs both eyes); counted in stats.json");
    if (recorder_ && !mono) {
      if (auto s = recorder_->write(frame); !s) {
        failure = s;
        break;
      }
    }
    recordMs.push_back(msSince(t0));

    t0 = monotonicNowNs();
    if (auto s = rig_.display->present(out); !s) {
      failure = s;
      break;
    }
    const TimestampNs presented = monotonicNowNs();
    if (o_.onPresented)
      o_.onPresented(out, stats_.frames, frame.truth != nullptr ? frame.truth->simTimeS : nsToSeconds(frame.timestampLeft - runStart_));
    presentMs.push_back(nsToSeconds(presented - t0) * 1e3);
    // The camera's timestamp is on this process's monotonic clock unless it lies ahead
    // of the acquire or far behind it (a fast-paced simulation's virtual clock).
    const bool cameraClock = frame.timestampLeft <= acquired && acquired - frame.timestampLeft < 1'000'000'000;
    if (!cameraClock) stats_.latencyFromCameraTimestamp = false;
    stats_.latencyMs.push_back(nsToSeconds(presented - frame.timestampLeft) * 1e3);
    latencyFromAcquireMs.push_back(nsToSeconds(presented - acquired) * 1e3);
    stats_.dropped = frame.droppedTotal;
    ++stats_.frames;
    const double frameMs = nsToSeconds(presented - frameStart) * 1e3;
    stats_.frameMs.push_back(frameMs);
    if (frameMs - acquireMs.back() > stats_.budgetMs) ++stats_.frameDeadlineMisses;
    if (o_.progress) o_.progress(stats_.frames, o_.frames);
    if (o_.onFrame) o_.onFrame(stats_, pose_);
  }
  stats_.durationS = nsToSeconds(monotonicNowNs() - runStart_);
  stats_.recordedFrames = recorder_ ? recorder_->count() : 0;
  stats_.behaviorEventsSent = bridge_ ? bridge_->sent() : 0;
  stats_.degraded = policy_.counts;
  // One origin for the whole run: the camera's clock only if every frame's timestamp was on ours.
  if (!stats_.latencyFromCameraTimestamp) stats_.latencyMs = std::move(latencyFromAcquireMs);
  if (events_) stats_.pressesWithoutControl = events_->stats().pressesWithoutControl;
  compositor_.reset();
  if (surface_ != nullptr) surface_->releaseCurrent();
  stopAll(rig_);
  if (!failure) return std::unexpected(failure.error());
  return stats_;
}

Result<RunStats> FrameLoop::run() {
  LoopRun run(rig_, options_);
  return run.run();
}

}  // namespace imp::pipeline
