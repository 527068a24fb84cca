#include "runtime/pipeline/session_feed.hpp"

#include "runtime/tracking/stereo_tracker.hpp"

namespace imp::pipeline {

SessionFeed::SessionFeed(std::shared_ptr<study::SessionRunner> runner, const std::string& rawDir)
    : runner_(std::move(runner)) {
  if (!rawDir.empty()) raw_.emplace(rawDir);
}

void SessionFeed::onEvents(const FrameEvents& f, behavior::Behavior* model) {
  study::SessionFrame now;
  now.timeS = f.timeS;
  now.frame = f.index;
  now.events = f.events;
  now.state = f.state;
  now.stateNames = model ? &model->stateNames() : nullptr;
  now.trackingMode = f.pose ? tracking::toString(f.pose->mode) : nullptr;
  now.droppedTotal = f.droppedTotal;
  const study::ModelSender send = [model](std::string_view event) -> Result<std::uint64_t> {
    if (model == nullptr) return fail(ErrorCode::InvalidState, "no behaviour model runs");
    return model->send(event);
  };
  runner_->onFrame(now, send);
}

void SessionFeed::onCameraFrame(const CameraFrame& frame) {
  if (!raw_ || !runner_->takeRawFrame()) return;
  if (raw_->add(frame)) return runner_->rawFrameWritten(std::nullopt);
  runner_->rawFrameWritten("raw recording stopped after " + std::to_string(raw_->frames()) +
                           " frames: " + raw_->failure().value_or("?"));
}

void chainSessionHooks(LoopHooks& hooks, const std::shared_ptr<SessionFeed>& feed,
                       std::shared_ptr<behavior::Behavior> model) {
  auto onEvents = hooks.onEvents;
  hooks.onEvents = [feed, model, onEvents](const FrameEvents& f) {
    if (onEvents) onEvents(f);
    feed->onEvents(f, model.get());
  };
  auto onPresentedFrame = hooks.onPresentedFrame;
  hooks.onPresentedFrame = [feed, onPresentedFrame](const PresentedFrame& f) {
    if (onPresentedFrame) onPresentedFrame(f);
    feed->onPresented(f);
  };
  auto onCameraFrame = hooks.onCameraFrame;
  hooks.onCameraFrame = [feed, onCameraFrame](const CameraFrame& f) {
    if (onCameraFrame) onCameraFrame(f);
    feed->onCameraFrame(f);
  };
  auto keepGoing = hooks.keepGoing;
  hooks.keepGoing = [feed, keepGoing] { return (!keepGoing || keepGoing()) && !feed->runner()->finished(); };
}

}  // namespace imp::pipeline
