#include "runtime/pipeline/frame_loop.hpp"

#include <opencv2/imgproc.hpp>
#include <optional>

#include "hal/ground_truth.hpp"
#include "runtime/common/image_mat.hpp"
#include "runtime/common/log.hpp"
#include "runtime/interaction/interaction.hpp"
#include "runtime/pipeline/overlay.hpp"
#include "runtime/pipeline/behavior_bridge.hpp"
#include "runtime/pipeline/recorder.hpp"
#include "runtime/pipeline/tracked_pose_source.hpp"
#include "runtime/tracking/pose_filter.hpp"
#include "runtime/tracking/roi_tag_detector.hpp"
#include "runtime/tracking/stereo_tracker.hpp"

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

Result<RunStats> FrameLoop::run() {
  auto log = log::get("pipeline");
  if (!rig_.camera || !rig_.display) return fail(ErrorCode::InvalidArgument, "the rig needs a camera and a display");
  // One ROI-tracking detector per eye: each follows its own image sequence.
  const tracking::TrackingConfig& tc = options_.tracking;
  auto leftDetector = tracking::RoiTagDetector::create(tc.detector, tc.roi);
  if (!leftDetector) return std::unexpected(leftDetector.error());
  auto rightDetector = tracking::RoiTagDetector::create(tc.detector, tc.roi);
  if (!rightDetector) return std::unexpected(rightDetector.error());
  std::optional<Recorder> recorder;
  if (!options_.recordDir.empty()) {
    auto r = Recorder::open(options_.recordDir, rig_.camera->calibration());
    if (!r) return std::unexpected(r.error());
    recorder.emplace(std::move(*r));
  }
  std::optional<tracking::StereoTracker> tracker;
  if (options_.board) tracker.emplace(*options_.board, rig_.camera->calibration(), tc.tracker);
  tracking::PoseFilter poseFilter(tc.filter);
  Eigen::Isometry3d shownPose = Eigen::Isometry3d::Identity();  // filtered when the filter is on

  std::optional<interaction::HandStage> hand;
  std::optional<interaction::Interaction> events;
  std::optional<BehaviorBridge> bridge;
  if (options_.behavior) bridge.emplace(*options_.behavior);
  std::optional<TrackedPoseSource> trackedPoses;
  if (options_.prototype && tracker)
    trackedPoses.emplace(options_.prototype->T_board_prototype, rig_.camera->calibration().T_camR_camL());
  interaction::PoseSource* poses = options_.poses ? options_.poses : (trackedPoses ? &*trackedPoses : nullptr);
  if (options_.prototype && options_.hand && poses) {
    hand.emplace(*options_.hand, *options_.prototype, rig_.camera->calibration(), *poses);
    events.emplace(*options_.prototype, rig_.knob ? rig_.knob->info().countsPerRevolution : 0);
  }

  RunStats stats;
  const std::size_t expected = options_.frames > 0 ? options_.frames : 1024;
  // One sample vector per stage, reserved up front so the loop never reallocates.
  auto stage = [&](const char* name) -> std::vector<double>& {
    auto& v = stats.stageMs[name];
    v.reserve(expected);
    return v;
  };
  auto& acquireMs = stage("acquire");
  auto& inputMs = stage("input");
  auto& detectMs = stage("detect");
  auto& trackMs = stage("track");
  auto& overlayMs = stage("overlay");
  auto& recordMs = stage("record");
  auto& presentMs = stage("present");
  std::vector<double>* handMs = hand ? &stage("hand") : nullptr;
  stats.frameMs.reserve(expected);
  stats.poseErrorMm.reserve(expected);
  stats.poseErrorDeg.reserve(expected);
  std::vector<SwitchEvent> switchEvents;
  std::vector<EncoderEvent> encoderEvents;
  switchEvents.reserve(64);
  encoderEvents.reserve(256);
  EyeWork eyes[2];
  int consecutiveErrors = 0;
  // Devices start last: every stage is built (the hand stage's colour table takes a
  // while), so a real-time camera does not drop its first frames waiting for them.
  if (auto s = startAll(rig_); !s) {
    stopAll(rig_);
    return std::unexpected(s.error());
  }
  const TimestampNs runStart = monotonicNowNs();
  Status failure;

  while ((options_.frames == 0 || stats.frames < options_.frames) && (!options_.keepGoing || options_.keepGoing())) {
    const TimestampNs frameStart = monotonicNowNs();
    auto lease = rig_.camera->acquire(kAcquireTimeoutNs);
    if (!lease) {
      if (lease.error().code == ErrorCode::NotFound) break;  // a replay ended
      ++stats.cameraErrors;
      if (consecutiveErrors++ == 0) log->warn("{}", lease.error().message);
      if (lease.error().code == ErrorCode::InvalidState || consecutiveErrors > options_.maxConsecutiveCameraErrors) {
        failure = std::unexpected(lease.error());
        break;
      }
      continue;
    }
    if (consecutiveErrors > 0) log->info("camera is back after {} failed acquires", consecutiveErrors);
    consecutiveErrors = 0;
    const StereoFrame& frame = **lease;
    acquireMs.push_back(msSince(frameStart));

    TimestampNs t0 = monotonicNowNs();
    switchEvents.clear();
    encoderEvents.clear();
    if (rig_.glove) {
      if (auto n = rig_.glove->poll(switchEvents); n) stats.switchEvents += *n;
    }
    if (rig_.knob) {
      if (auto n = rig_.knob->poll(encoderEvents); n) stats.encoderEvents += *n;
    }
    if (rig_.haptic) (void)rig_.haptic->readState();
    for (const SwitchEvent& e : switchEvents)
      log->info("glove switch {} (#{})", e.pressed ? "pressed" : "released", e.sequence);
    inputMs.push_back(msSince(t0));

    t0 = monotonicNowNs();
    const std::vector<tracking::TagDetection>* detected[2] = {nullptr, nullptr};
    tracking::RoiTagDetector* detectors[2] = {leftDetector->get(), rightDetector->get()};
    const ImageView* images[2] = {&frame.left, &frame.right};
    for (int e = 0; e < 2; ++e) {
      cv::cvtColor(toMat(*images[e]), eyes[e].gray, cv::COLOR_BGR2GRAY);
      if (auto d = detectors[e]->detect(toView(eyes[e].gray, PixelFormat::Gray8)); d) {
        detected[e] = *d;
        stats.tagsDetected += (*d)->size();
      }
    }
    detectMs.push_back(msSince(t0));

    t0 = monotonicNowNs();
    const tracking::TrackingResult* pose = nullptr;
    if (tracker) {
      static const std::vector<tracking::TagDetection> none;
      pose = &tracker->track(detected[0] ? *detected[0] : none, detected[1] ? *detected[1] : none);
      ++stats.trackingModes[static_cast<int>(pose->mode)];
      if (!pose->lost) shownPose = poseFilter.filter(pose->T_camL_board, frame.timestampLeft);
      if (!pose->lost && frame.truth != nullptr) {
        const Eigen::Isometry3d& truth = frame.truth->left.T_cam_board;
        stats.poseErrorMm.push_back((pose->T_camL_board.translation() - truth.translation()).norm() * 1e3);
        stats.poseErrorDeg.push_back(
            Eigen::AngleAxisd(pose->T_camL_board.linear().transpose() * truth.linear()).angle() * 180.0 / M_PI);
      }
    }
    if (trackedPoses) trackedPoses->update(pose);
    trackMs.push_back(msSince(t0));

    t0 = monotonicNowNs();
    const interaction::HandOutput* handOut = nullptr;
    if (hand) {
      if (auto h = hand->process(frame); h) {
        handOut = &h->get();
      } else if (stats.handErrors++ == 0) {
        log->warn("hand stage: {} (further failures are counted in stats.json)", h.error().message);
      }
      if (handOut != nullptr) stats.fingertipsFound += handOut->eyes[0].tip.found + handOut->eyes[1].tip.found;
      // A frame the stage could not see enables nothing: no press may go to a stale control.
      events->setHovered(handOut != nullptr ? handOut->hit.control : nullptr);
      for (const SwitchEvent& e : switchEvents) events->onSwitch(e);
      for (const EncoderEvent& e : encoderEvents) events->onEncoder(e);
      // No behaviour link yet: the loop is the queue's consumer and logs what it would send.
      interaction::InteractionEvent ev;
      while (events->events().tryPop(ev)) {
        ++stats.interactionEvents;
        log->info("{}({}{}) #{}", interaction::toString(ev.type), ev.id(),
                  ev.type == interaction::InteractionEvent::Type::KnobRotated ? ", " + std::to_string(ev.angleRad) : "",
                  ev.sequence);
        if (bridge && !bridge->forward(ev) && stats.behaviorEventsRefused++ == 0)
          log->warn("the behaviour model took no event '{}' (not in prototype.behavior.events, or its queue is full)", ev.id());
      }
      handMs->push_back(msSince(t0));
    }

    t0 = monotonicNowNs();
    // The model's latest state, read once for both eyes.
    static const std::string kNoModel;
    const std::string& behaviorLine = bridge ? bridge->refresh() : kNoModel;
    for (int e = 0; e < 2; ++e) {
      toMat(*images[e]).copyTo(eyes[e].composed);
      OverlayInfo info;
      info.tags = detected[e];
      info.eye = e == 0 ? "left" : "right";
      info.timeS = nsToSeconds(frame.timestampLeft - runStart);
      if (frame.truth != nullptr) {
        info.truth = e == 0 ? &frame.truth->left : &frame.truth->right;
        info.hoveredControl = frame.truth->hoveredControl;
        info.timeS = frame.truth->simTimeS;
      }
      info.switchPressed = rig_.glove && rig_.glove->pressed();
      info.knobCount = rig_.knob ? rig_.knob->count() : 0;
      if (pose != nullptr && pose->everTracked) {
        info.trackingMode = tracking::toString(pose->mode);
        info.poseHeld = pose->lost;
        info.T_cam_board = e == 0 ? shownPose : rig_.camera->calibration().T_camR_camL() * shownPose;
        info.intrinsics = e == 0 ? &rig_.camera->calibration().left : &rig_.camera->calibration().right;
      }
      if (handOut != nullptr) {
        info.tipFound = handOut->eyes[e].tip.found;
        info.tipPx = handOut->eyes[e].tip.px;
        if (e == 0 && handOut->hit.control != nullptr) info.pointedControl = handOut->hit.control->id;
      }
      if (bridge) info.behaviorLine = behaviorLine;
      drawOverlay(eyes[e].composed, info);
    }
    overlayMs.push_back(msSince(t0));

    t0 = monotonicNowNs();
    if (recorder) {
      if (auto s = recorder->write(frame); !s) {
        failure = s;
        break;
      }
    }
    recordMs.push_back(msSince(t0));

    t0 = monotonicNowNs();
    const CompositedFrame out{toView(eyes[0].composed, PixelFormat::Bgr8), toView(eyes[1].composed, PixelFormat::Bgr8), frame.timestampLeft, frame.sequence};
    if (auto s = rig_.display->present(out); !s) {
      failure = s;
      break;
    }
    presentMs.push_back(msSince(t0));
    stats.dropped = frame.droppedTotal;
    ++stats.frames;
    stats.frameMs.push_back(msSince(frameStart));
    if (options_.progress) options_.progress(stats.frames, options_.frames);
    if (options_.onFrame) options_.onFrame(stats, pose);
  }
  stats.durationS = nsToSeconds(monotonicNowNs() - runStart);
  stats.recordedFrames = recorder ? recorder->count() : 0;
  stats.behaviorEventsSent = bridge ? bridge->sent() : 0;
  if (events) stats.pressesWithoutControl = events->stats().pressesWithoutControl;
  stopAll(rig_);
  if (!failure) return std::unexpected(failure.error());
  return stats;
}

}  // namespace imp::pipeline
