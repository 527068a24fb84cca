#pragma once
// A study session inside a running frame loop (`imp run --study`, the daemon's
// start-session): the loop's hooks feed it each frame and each shown frame; the
// operator's commands reach it from any thread (control socket, scripted operator)
// and are applied on the loop's thread at the next frame. Writes the session folder
// of runtime/study/README.md: timeline.jsonl, session.json, left.mp4, right.mp4 (or .webm),
// and raw/ when asked (recordRaw).
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/raw_recording.hpp"
#include "runtime/study/session.hpp"
#include "runtime/study/session_video.hpp"

namespace imp::app {

// An operator command due at a time of the session's clock (a simulated study's operator).
struct ScheduledCommand {
  double atS = 0;
  study::OperatorCommand command;
  bool stopSession = false;  // instead of `command`: end the session
};

class SessionRunner {
 public:
  // `video`: the session video's settings; nullopt = no video. `eyeW` x `eyeH`: the
  // calibrated eye (the video's size before video.scale).
  SessionRunner(std::string dir, study::SessionSetup setup, std::vector<ScheduledCommand> schedule,
                std::optional<media::VideoSettings> video, int eyeW, int eyeH);
  ~SessionRunner();

  // Any thread. A mark is numbered here (the number it returns; -1 for other commands), so
  // that the reply to it names the mark a later edit-mark corrects.
  std::int64_t post(study::OperatorCommand command);
  // Whether the session would take `command` (an answer on its study's questionnaires), so
  // that a reply of "queued" means it will be applied.
  Status check(const study::OperatorCommand& command) const;
  void requestEnd(std::string status);
  bool finished() const;
  // Why the session's timeline is losing lines, while it is (a full disk).
  std::optional<std::string> writeFailure() const;
  // Any thread: the running task as of the last frame (null between tasks), for status.
  json::Json progressJson() const;
  // The session's outcome once finished: its summary, or why it failed.
  Result<json::Json> outcome() const;

  // The loop's thread: every frame (model events may be sent from here) and every frame shown.
  void onEvents(const pipeline::FrameEvents& frame, behavior::Behavior* model);
  void onPresented(const PresentedFrame& frame);
  // After the loop: ends a session still open (status "stopped") and closes its files.
  void finish(const std::string& status);

  // Records the session's camera frames and input events into `dir` (raw/, which `imp
  // replay` plays back) from its first frame to its last. Before any loop feeds it.
  void recordRaw(std::string dir);
  // The loop's thread, after onEvents of the same frame (LoopHooks::onCameraFrame).
  void onCameraFrame(const pipeline::CameraFrame& frame);
  // Why the raw recording stopped, once it has; the session goes on without it.
  std::optional<std::string> rawFailure() const;
  // False from the frame the session ends in until that frame is recorded too: what a
  // stop-session waits for, so that raw/ is whole when its reply comes.
  bool rawSettled() const { return !rawPending_; }

  const std::string& dir() const { return dir_; }
  const std::string& studyFile() const { return setup_.studyFile; }

 private:
  study::SessionFrame sessionFrame(const pipeline::FrameEvents& frame, behavior::Behavior* model) const;
  void close(const std::string& status, const study::SessionFrame& now);
  void failWith(const Error& error);
  Status checkTaskFlow(const std::string& cmd) const;

  std::string dir_;
  study::SessionSetup setup_;
  std::vector<ScheduledCommand> schedule_;
  std::size_t scheduled_ = 0;
  std::optional<study::StudySession> session_;
  std::unique_ptr<study::SessionVideo> video_;
  std::optional<media::VideoSettings> videoSettings_;
  int eyeW_, eyeH_;
  study::SessionFrame last_;
  mutable std::mutex mutex_;
  std::vector<study::OperatorCommand> inbox_;
  std::int64_t nextMark_ = 0;
  bool taskRunning_ = false;  // the session's, as of the last frame
  std::size_t nextTask_ = 0;
  std::optional<std::string> endRequest_;
  bool finished_ = false;
  std::optional<Error> error_;
  std::optional<std::string> writeFailure_;
  std::optional<study::TaskProgress> progress_;
  double lastRetryS_ = 0;
  json::Json summary_;
  std::unique_ptr<pipeline::RawRecording> raw_;
  bool rawDue_ = false;  // this frame is the session's: onEvents ran with it open
  std::atomic<bool> rawPending_{false};
  std::optional<std::string> rawFailure_;
};

}  // namespace imp::app
