#include "runtime/study/session_runner.hpp"

#include <filesystem>
#include <utility>

#include "runtime/core/file_write.hpp"
#include "runtime/core/log.hpp"

namespace imp::study {

SessionRunner::SessionRunner(std::string dir, SessionSetup setup, std::vector<ScheduledCommand> schedule,
                             std::optional<media::VideoSettings> video, int eyeW, int eyeH)
    : dir_(std::move(dir)), setup_(std::move(setup)), schedule_(std::move(schedule)), videoSettings_(video),
      eyeW_(eyeW), eyeH_(eyeH) {}

SessionRunner::~SessionRunner() {
  if (video_) video_->close();
}

Status SessionRunner::check(const OperatorCommand& command) const {
  if (auto failing = writeFailure())
    return fail(ErrorCode::Io, "session " + setup_.participant + ": " + command.cmd +
                                   " not taken: the timeline is losing lines: " + *failing);
  if (command.cmd == "mark" && !command.type.empty() && !findMarkerType(setup_.markers, command.type)) {
    std::string ids;
    for (const MarkerType& m : setup_.markers) ids += (ids.empty() ? "" : ", ") + m.id;
    return fail(ErrorCode::InvalidArgument, "mark: no marker type '" + command.type + "' in the study (" +
                                                (ids.empty() ? "it has no markers:" : ids) + ")");
  }
  if (command.cmd == "next-task" || command.cmd == "abort-task") return checkTaskFlow(command.cmd);
  if (command.cmd == "edit-mark") {
    std::lock_guard lock(mutex_);
    if (command.mark < 0 || command.mark >= nextMark_)
      return fail(ErrorCode::InvalidArgument, "edit-mark: no mark " + std::to_string(command.mark) + " in this session");
  }
  if (command.cmd != "answer") return {};
  return checkAnswer(setup_.questionnaires, command.questionnaire, command.item, command.value);
}

// What the session will be once the commands queued before this one are applied: a refusal
// here is the one the loop's thread would log (a task may still end by itself meanwhile).
Status SessionRunner::checkTaskFlow(const std::string& cmd) const {
  std::lock_guard lock(mutex_);
  bool running = taskRunning_;
  std::size_t next = nextTask_;
  for (const OperatorCommand& c : inbox_) {
    if (c.cmd == "next-task" && next < setup_.tasks.size()) running = true, ++next;
    if (c.cmd == "abort-task") running = false;
  }
  if (cmd == "abort-task" && !running) return fail(ErrorCode::InvalidState, "abort-task: no task is running");
  if (cmd == "next-task" && next >= setup_.tasks.size())
    return fail(ErrorCode::InvalidState, "next-task: all " + std::to_string(setup_.tasks.size()) + " tasks are done");
  return {};
}

std::int64_t SessionRunner::post(OperatorCommand command) {
  std::lock_guard lock(mutex_);
  if (command.cmd == "mark") command.mark = nextMark_++;
  const std::int64_t mark = command.mark;
  inbox_.push_back(std::move(command));
  return mark;
}

void SessionRunner::requestEnd(std::string status) {
  std::lock_guard lock(mutex_);
  if (!endRequest_) endRequest_ = std::move(status);
}

std::optional<std::string> SessionRunner::writeFailure() const {
  std::lock_guard lock(mutex_);
  return writeFailure_;
}

bool SessionRunner::finished() const {
  std::lock_guard lock(mutex_);
  return finished_;
}

Result<json::Json> SessionRunner::outcome() const {
  std::lock_guard lock(mutex_);
  if (error_) return std::unexpected(*error_);
  return summary_;
}

void SessionRunner::failWith(const Error& error) {
  log::get("study")->error("session {}: {}", setup_.participant, error.message);
  std::lock_guard lock(mutex_);
  if (!error_) error_ = error;
}

// The session's own failures (a full disk) end the session, never the run: the
// participant's station keeps working while the operator is told.
// This frame's commands: those posted (copied, and taken off the inbox only with the state
// they lead to, by publish: check() always sees either the queued command or its effect),
// then the schedule's that are due; `end` the session's end, asked or scheduled; `posted`
// how many came from the inbox.
std::vector<OperatorCommand> SessionRunner::takeCommands(const SessionFrame& now, std::optional<std::string>& end,
                                                       std::size_t& posted) {
  std::vector<OperatorCommand> commands;
  {
    std::lock_guard lock(mutex_);
    commands = inbox_;
    end = endRequest_;
  }
  posted = commands.size();
  const double sessionT = now.timeS - session_->startS();
  for (; scheduled_ < schedule_.size() && schedule_[scheduled_].atS <= sessionT; ++scheduled_) {
    if (schedule_[scheduled_].stopSession) {
      end = end.value_or("complete");
      continue;
    }
    commands.push_back(schedule_[scheduled_].command);
    if (commands.back().cmd == "mark" && commands.back().mark < 0) {
      std::lock_guard lock(mutex_);
      commands.back().mark = nextMark_++;
    }
  }
  return commands;
}

// The session's state as of this frame, for the other threads; the `posted` commands off
// the inbox. A failing timeline is told at once - in status and the next reply - and cleared
// when lines go down again; the session goes on (issue 30: the disk filled, and every mark
// still replied ok).
void SessionRunner::publish(std::size_t posted) {
  std::lock_guard lock(mutex_);
  if (writeFailure_ != session_->writeFailure() && session_->writeFailure())
    log::get("study")->error("session {}: the timeline is losing lines: {}", setup_.participant, *session_->writeFailure());
  writeFailure_ = session_->writeFailure();
  inbox_.erase(inbox_.begin(), inbox_.begin() + static_cast<std::ptrdiff_t>(posted));
  taskRunning_ = session_->taskRunning();
  nextTask_ = session_->nextTaskIndex();
  progress_ = session_->progress();
}

void SessionRunner::onFrame(SessionFrame now, const ModelSender& send) {
  rawDue_ = false;
  if (finished()) return;
  now.droppedVideo = video_ ? video_->dropped() : 0;
  last_ = now;
  if (!session_) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) return failWith({ErrorCode::Io, dir_ + ": " + ec.message()}), close("failed", now);
    auto s = StudySession::begin(dir_ + "/timeline.jsonl", setup_, now.timeS, now.frame);
    if (!s) return failWith(s.error()), close("failed", now);
    session_.emplace(std::move(*s));
    if (videoSettings_) video_ = std::make_unique<SessionVideo>(dir_, *videoSettings_, eyeW_, eyeH_);
  }
  std::optional<std::string> end;
  std::size_t posted = 0;
  const std::vector<OperatorCommand> commands = takeCommands(now, end, posted);
  for (const OperatorCommand& c : commands)
    if (auto s = session_->apply(c, now, send); !s)
      log::get("study")->warn("session {}: {}", setup_.participant, s.error().message);
  if (session_->writeFailure() && now.timeS - lastRetryS_ >= 1.0) {  // a quiet session is told too when it clears
    lastRetryS_ = now.timeS;
    (void)session_->retryTimeline(now);
  }
  const Status observed = session_->observe(now);
  publish(posted);
  if (!observed && !session_->writeFailure()) return failWith(observed.error()), close("failed", now);
  rawDue_ = true;  // the frame it ends in too: its events are on the timeline
  if (end && expectsRaw_) rawPending_ = true;
  if (end) close(*end, now);
}

void SessionRunner::onPresented(const PresentedFrame& frame) {
  if (video_ && session_ && !session_->ended()) video_->offer(frame);
}

void SessionRunner::close(const std::string& status, const SessionFrame& now) {
  json::Json summary = json::Json::object();
  if (session_) {
    SessionFrame last = now;
    last.droppedVideo = video_ ? video_->dropped() : 0;
    if (auto s = session_->logVideoDrops(last); !s) failWith(s.error());
    if (auto s = session_->end(status, now); !s) failWith(s.error());
    summary = session_->summaryJson(status);
    if (const auto& failing = session_->writeFailure()) summary["timeline_error"] = *failing;
  }
  if (auto failing = rawFailure()) summary["raw_error"] = *failing;
  if (video_) {
    const VideoStats v = video_->close();
    summary["video"] = {{"codec", v.codec},     {"frames", v.written}, {"presented", v.presented},
                        {"dropped", v.dropped}, {"bytes", v.bytes}};
    if (!v.error.empty()) summary["video"]["error"] = v.error;
  }
  if (session_)
    if (auto s = files::writeAtomically(dir_ + "/session.json", json::formatJson(summary, json::Layout::Block) + "\n"); !s)
      failWith(s.error());
  std::lock_guard lock(mutex_);
  summary_ = summary;
  progress_.reset();
  finished_ = true;
}

json::Json SessionRunner::progressJson() const {
  std::lock_guard lock(mutex_);
  return progress_ ? taskProgressJson(*progress_) : json::Json(nullptr);
}

void SessionRunner::finish(const std::string& status) {
  if (!finished()) close(status, last_);
}

std::optional<std::string> SessionRunner::rawFailure() const {
  std::lock_guard lock(mutex_);
  return rawFailure_;
}

// A recording that stops is told like the timeline's failures - in status and the replies
// (rawFailure) - and put on the timeline as a mark, where the replay's end is explained.
void SessionRunner::rawFrameWritten(const std::optional<std::string>& stopped) {
  rawPending_ = false;
  if (!stopped) return;
  const std::string& why = *stopped;
  log::get("study")->error("session {}: {}", setup_.participant, why);
  {
    std::lock_guard lock(mutex_);
    rawFailure_ = why;
  }
  if (!session_ || session_->ended()) return;
  SessionFrame now = last_;
  now.events = {};  // onEvents logged this frame's
  const ModelSender none = [](std::string_view) -> Result<std::uint64_t> {
    return fail(ErrorCode::InvalidState, "a mark sends nothing");
  };
  (void)session_->apply({.cmd = "mark", .note = why}, now, none);
}

}  // namespace imp::study
