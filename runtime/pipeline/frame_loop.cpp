#include "runtime/pipeline/frame_loop.hpp"

#include <opencv2/imgproc.hpp>
#include <optional>

#include "hal/ground_truth.hpp"
#include "runtime/common/log.hpp"
#include "runtime/interaction/interaction.hpp"
#include "runtime/pipeline/overlay.hpp"
#include "runtime/pipeline/recorder.hpp"

namespace imp::pipeline {
namespace {

constexpr TimestampNs kAcquireTimeoutNs = 1'000'000'000;

cv::Mat asMat(const ImageView& v) { return cv::Mat(v.height, v.width, CV_8UC3, v.data, v.stride); }
ImageView asView(cv::Mat& m) { return ImageView{m.cols, m.rows, m.step, PixelFormat::Bgr8, m.data}; }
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
  auto leftDetector = tracking::AprilTagDetector::create(options_.detector);
  if (!leftDetector) return std::unexpected(leftDetector.error());
  auto rightDetector = tracking::AprilTagDetector::create(options_.detector);
  if (!rightDetector) return std::unexpected(rightDetector.error());
  std::optional<Recorder> recorder;
  if (!options_.recordDir.empty()) {
    auto r = Recorder::open(options_.recordDir, rig_.camera->calibration());
    if (!r) return std::unexpected(r.error());
    recorder.emplace(std::move(*r));
  }
  if (auto s = startAll(rig_); !s) {
    stopAll(rig_);
    return std::unexpected(s.error());
  }

  std::optional<interaction::HandStage> hand;
  std::optional<interaction::Interaction> events;
  if (options_.prototype && options_.hand && options_.poses) {
    hand.emplace(*options_.hand, *options_.prototype, rig_.camera->calibration(), *options_.poses);
    events.emplace(*options_.prototype, rig_.knob ? rig_.knob->info().countsPerRevolution : 0);
  }

  RunStats stats;
  const std::size_t expected = options_.frames > 0 ? options_.frames : 1024;
  for (const char* stage : {"acquire", "input", "detect", "overlay", "record", "present"})
    stats.stageMs[stage].reserve(expected);
  if (hand) stats.stageMs["hand"].reserve(expected);
  stats.frameMs.reserve(expected);
  std::vector<SwitchEvent> switchEvents;
  std::vector<EncoderEvent> encoderEvents;
  switchEvents.reserve(64);
  encoderEvents.reserve(256);
  EyeWork eyes[2];
  int consecutiveErrors = 0;
  const TimestampNs runStart = monotonicNowNs();
  Status failure;

  while (options_.frames == 0 || stats.frames < options_.frames) {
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
    stats.stageMs["acquire"].push_back(msSince(frameStart));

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
    stats.stageMs["input"].push_back(msSince(t0));

    t0 = monotonicNowNs();
    const std::vector<tracking::TagDetection>* detected[2] = {nullptr, nullptr};
    tracking::AprilTagDetector* detectors[2] = {leftDetector->get(), rightDetector->get()};
    const ImageView* images[2] = {&frame.left, &frame.right};
    for (int e = 0; e < 2; ++e) {
      cv::cvtColor(asMat(*images[e]), eyes[e].gray, cv::COLOR_BGR2GRAY);
      ImageView gray{eyes[e].gray.cols, eyes[e].gray.rows, eyes[e].gray.step, PixelFormat::Gray8, eyes[e].gray.data};
      if (auto d = detectors[e]->detect(gray); d) {
        detected[e] = *d;
        stats.tagsDetected += (*d)->size();
      }
    }
    stats.stageMs["detect"].push_back(msSince(t0));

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
      }
      stats.stageMs["hand"].push_back(msSince(t0));
    }

    t0 = monotonicNowNs();
    for (int e = 0; e < 2; ++e) {
      asMat(*images[e]).copyTo(eyes[e].composed);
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
      if (handOut != nullptr) {
        info.tipFound = handOut->eyes[e].tip.found;
        info.tipPx = handOut->eyes[e].tip.px;
        if (e == 0 && handOut->hit.control != nullptr) info.pointedControl = handOut->hit.control->id;
      }
      drawOverlay(eyes[e].composed, info);
    }
    stats.stageMs["overlay"].push_back(msSince(t0));

    t0 = monotonicNowNs();
    if (recorder) {
      if (auto s = recorder->write(frame); !s) {
        failure = s;
        break;
      }
    }
    stats.stageMs["record"].push_back(msSince(t0));

    t0 = monotonicNowNs();
    const CompositedFrame out{asView(eyes[0].composed), asView(eyes[1].composed), frame.timestampLeft, frame.sequence};
    if (auto s = rig_.display->present(out); !s) {
      failure = s;
      break;
    }
    stats.stageMs["present"].push_back(msSince(t0));
    stats.dropped = frame.droppedTotal;
    ++stats.frames;
    stats.frameMs.push_back(msSince(frameStart));
    if (options_.progress) options_.progress(stats.frames, options_.frames);
  }
  stats.durationS = nsToSeconds(monotonicNowNs() - runStart);
  stats.recordedFrames = recorder ? recorder->count() : 0;
  if (events) stats.pressesWithoutControl = events->stats().pressesWithoutControl;
  stopAll(rig_);
  if (!failure) return std::unexpected(failure.error());
  return stats;
}

}  // namespace imp::pipeline
