#pragma once
// What a frame loop hands a study session (runtime/study/session_runner.hpp): each
// frame's events, state and tracking mode as the session's frame, the model to send a
// task's events to, each shown frame for the session video, and - when the session records
// raw/ - the camera frames that are the session's (a RawRecording, `imp replay`'s input).
// On the loop's thread only; the runner it feeds takes the operator's commands from any.
#include <memory>
#include <optional>

#include "runtime/behavior/behavior.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/raw_recording.hpp"
#include "runtime/study/session_runner.hpp"

namespace imp::pipeline {

class SessionFeed {
 public:
  // `rawDir`: where the session's raw/ goes; empty: not recorded.
  SessionFeed(std::shared_ptr<study::SessionRunner> runner, const std::string& rawDir);

  // `model`: the run's (null: none), which the session's tasks send their events to - the
  // run's, not the session's: a daemon's session may start on the run after a reload.
  void onEvents(const FrameEvents& frame, behavior::Behavior* model);
  void onPresented(const PresentedFrame& frame) { runner_->onPresented(frame); }
  void onCameraFrame(const CameraFrame& frame);

  const std::shared_ptr<study::SessionRunner>& runner() const { return runner_; }

 private:
  std::shared_ptr<study::SessionRunner> runner_;
  std::optional<RawRecording> raw_;
};

// The feed's hooks chained after those already in `hooks`; the run ends when the session does.
void chainSessionHooks(LoopHooks& hooks, const std::shared_ptr<SessionFeed>& feed,
                       std::shared_ptr<behavior::Behavior> model);

}  // namespace imp::pipeline
