#pragma once
// The operator's window of `imp run --preview` (dissertation 5.3.3: the observer beside the
// participant, who times each task and notes what happens): the participant's left eye,
// the session's task in a line over it, and keys for the session - n next task, a abort
// the task, m a mark, q stop the session. Needs OpenCV highgui and a display; shown from
// the frame loop's thread, so a key reaches the session at the next frame.
#include <memory>
#include <optional>

#include "hal/display.hpp"
#include "runtime/study/session_runner.hpp"

namespace imp::app {

// What a key of the preview asks; nothing for other keys.
struct PreviewKey {
  std::optional<study::OperatorCommand> command;
  bool stopSession = false;
};
PreviewKey previewKey(int key);

class SessionPreview {
 public:
  // Fails, saying why, without highgui or a display.
  static Result<std::unique_ptr<SessionPreview>> open(std::shared_ptr<study::SessionRunner> runner);
  ~SessionPreview();
  void show(const CompositedFrame& frame, double timeS);

 private:
  explicit SessionPreview(std::shared_ptr<study::SessionRunner> runner) : runner_(std::move(runner)) {}
  std::shared_ptr<study::SessionRunner> runner_;
  int marks_ = 0;
};

}  // namespace imp::app
