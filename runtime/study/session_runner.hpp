#pragma once
// A study session inside a running frame loop (`imp run --study`, the daemon's
// start-session): the loop feeds it each frame and each shown frame (through
// pipeline::SessionFeed); the operator's commands reach it from any thread (control
// socket, scripted operator) and are applied on the loop's thread at the next frame.
// Writes the session folder of runtime/study/README.md: timeline.jsonl, session.json,
// left.mp4, right.mp4 (or .webm); it says which camera frames are the session's, for the
// raw/ the feed records when asked (expectRaw).
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "runtime/core/presented_frame.hpp"
#include "runtime/study/session.hpp"
#include "runtime/study/session_video.hpp"

namespace imp::study {

// An operator command due at a time of the session's clock (a simulated study's operator).
struct ScheduledCommand {
  double atS = 0;
  OperatorCommand command;
  bool stopSession = false;  // instead of `command`: end the session
};

class SessionRunner {
 public:
  // `video`: the session video's settings; nullopt = no video. `eyeW` x `eyeH`: the
  // calibrated eye (the video's size before video.scale).
  SessionRunner(std::string dir, SessionSetup setup, std::vector<ScheduledCommand> schedule,
                std::optional<media::VideoSettings> video, int eyeW, int eyeH);
  ~SessionRunner();

  // Any thread. A mark is numbered here (the number it returns; -1 for other commands), so
  // that the reply to it names the mark a later edit-mark corrects.
  std::int64_t post(OperatorCommand command);
  // Whether the session would take `command` (an answer on its study's questionnaires), so
  // that a reply of "queued" means it will be applied.
  Status check(const OperatorCommand& command) const;
  void requestEnd(std::string status);
  bool finished() const;
  // Why the session's timeline is losing lines, while it is (a full disk).
  std::optional<std::string> writeFailure() const;
  // Any thread: the running task as of the last frame (null between tasks), for status.
  json::Json progressJson() const;
  // The session's outcome once finished: its summary, or why it failed.
  Result<json::Json> outcome() const;

  // The loop's thread: every frame (`send` takes the model's events; now.droppedVideo is
  // the runner's own) and every frame shown.
  void onFrame(SessionFrame now, const ModelSender& send);
  void onPresented(const PresentedFrame& frame);
  // After the loop: ends a session still open (status "stopped") and closes its files.
  void finish(const std::string& status);

  // raw/ is recorded (by the feed) from the session's first frame to its last. Before any frame.
  void expectRaw() { expectsRaw_ = true; }
  // The loop's thread, after onFrame of the same frame: whether this camera frame is the
  // session's, to be recorded; then, once it is written, why the recording stopped (nullopt:
  // it did not).
  bool takeRawFrame() { return expectsRaw_ && std::exchange(rawDue_, false); }
  void rawFrameWritten(const std::optional<std::string>& stopped);
  // Why the raw recording stopped, once it has; the session goes on without it.
  std::optional<std::string> rawFailure() const;
  // False from the frame the session ends in until that frame is recorded too: what a
  // stop-session waits for, so that raw/ is whole when its reply comes.
  bool rawSettled() const { return !rawPending_; }

  const std::string& dir() const { return dir_; }
  const std::string& studyFile() const { return setup_.studyFile; }

 private:
  std::vector<OperatorCommand> takeCommands(const SessionFrame& now, std::optional<std::string>& end, std::size_t& posted);
  void publish(std::size_t posted);
  void close(const std::string& status, const SessionFrame& now);
  void failWith(const Error& error);
  Status checkTaskFlow(const std::string& cmd) const;

  std::string dir_;
  SessionSetup setup_;
  std::vector<ScheduledCommand> schedule_;
  std::size_t scheduled_ = 0;
  std::optional<StudySession> session_;
  std::unique_ptr<SessionVideo> video_;
  std::optional<media::VideoSettings> videoSettings_;
  int eyeW_, eyeH_;
  SessionFrame last_;
  mutable std::mutex mutex_;
  std::vector<OperatorCommand> inbox_;
  std::int64_t nextMark_ = 0;
  bool taskRunning_ = false;  // the session's, as of the last frame
  std::size_t nextTask_ = 0;
  std::optional<std::string> endRequest_;
  bool finished_ = false;
  std::optional<Error> error_;
  std::optional<std::string> writeFailure_;
  std::optional<TaskProgress> progress_;
  double lastRetryS_ = 0;
  json::Json summary_;
  bool expectsRaw_ = false;
  bool rawDue_ = false;  // this frame is the session's: onEvents ran with it open
  std::atomic<bool> rawPending_{false};
  std::optional<std::string> rawFailure_;
};

}  // namespace imp::study
