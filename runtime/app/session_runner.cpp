#include "runtime/app/session_runner.hpp"

#include <filesystem>

#include "runtime/core/file_write.hpp"
#include "runtime/core/log.hpp"

namespace imp::app {

SessionRunner::SessionRunner(std::string dir, study::SessionSetup setup, std::vector<ScheduledCommand> schedule,
                             std::optional<media::VideoSettings> video, int eyeW, int eyeH)
    : dir_(std::move(dir)), setup_(std::move(setup)), schedule_(std::move(schedule)), videoSettings_(video),
      eyeW_(eyeW), eyeH_(eyeH) {}

SessionRunner::~SessionRunner() {
  if (video_) video_->close();
}

Status SessionRunner::check(const study::OperatorCommand& command) const {
  if (command.cmd != "answer") return {};
  return study::checkAnswer(setup_.questionnaires, command.questionnaire, command.item, command.value);
}

void SessionRunner::post(study::OperatorCommand command) {
  std::lock_guard lock(mutex_);
  inbox_.push_back(std::move(command));
}

void SessionRunner::requestEnd(std::string status) {
  std::lock_guard lock(mutex_);
  if (!endRequest_) endRequest_ = std::move(status);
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

study::SessionFrame SessionRunner::sessionFrame(const pipeline::FrameEvents& f, behavior::Behavior* model) const {
  study::SessionFrame s;
  s.timeS = f.timeS;
  s.frame = f.index;
  s.events = f.events;
  s.state = f.state;
  s.stateNames = model ? &model->stateNames() : nullptr;
  s.trackingMode = f.pose ? tracking::toString(f.pose->mode) : nullptr;
  s.droppedTotal = f.droppedTotal;
  s.droppedVideo = video_ ? video_->dropped() : 0;
  return s;
}

void SessionRunner::failWith(const Error& error) {
  log::get("study")->error("session {}: {}", setup_.participant, error.message);
  std::lock_guard lock(mutex_);
  if (!error_) error_ = error;
}

// The session's own failures (a full disk) end the session, never the run: the
// participant's station keeps working while the operator is told.
void SessionRunner::onEvents(const pipeline::FrameEvents& frame, behavior::Behavior* model) {
  if (finished()) return;
  const study::SessionFrame now = sessionFrame(frame, model);
  last_ = now;
  if (!session_) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) return failWith({ErrorCode::Io, dir_ + ": " + ec.message()}), close("failed", now);
    auto s = study::StudySession::begin(dir_ + "/timeline.jsonl", setup_, now.timeS, now.frame);
    if (!s) return failWith(s.error()), close("failed", now);
    session_.emplace(std::move(*s));
    if (videoSettings_) video_ = std::make_unique<study::SessionVideo>(dir_, *videoSettings_, eyeW_, eyeH_);
  }
  const study::ModelSender send = [model](std::string_view event) -> Result<std::uint64_t> {
    if (model == nullptr) return fail(ErrorCode::InvalidState, "no behaviour model runs");
    return model->send(event);
  };
  std::vector<study::OperatorCommand> commands;
  std::optional<std::string> end;
  {
    std::lock_guard lock(mutex_);
    commands.swap(inbox_);
    end = endRequest_;
  }
  const double sessionT = now.timeS - session_->startS();
  for (; scheduled_ < schedule_.size() && schedule_[scheduled_].atS <= sessionT; ++scheduled_) {
    if (schedule_[scheduled_].stopSession) end = end.value_or("complete");
    else commands.push_back(schedule_[scheduled_].command);
  }
  for (const study::OperatorCommand& c : commands)
    if (auto s = session_->apply(c, now, send); !s)
      log::get("study")->warn("session {}: {}", setup_.participant, s.error().message);
  if (auto s = session_->observe(now); !s) return failWith(s.error()), close("failed", now);
  if (end) close(*end, now);
}

void SessionRunner::onPresented(const PresentedFrame& frame) {
  if (video_ && session_ && !session_->ended()) video_->offer(frame);
}

void SessionRunner::close(const std::string& status, const study::SessionFrame& now) {
  json::Json summary = json::Json::object();
  if (session_) {
    study::SessionFrame last = now;
    last.droppedVideo = video_ ? video_->dropped() : 0;
    if (auto s = session_->logVideoDrops(last); !s) failWith(s.error());
    if (auto s = session_->end(status, now); !s) failWith(s.error());
    summary = session_->summaryJson(status);
  }
  if (video_) {
    const study::VideoStats v = video_->close();
    summary["video"] = {{"codec", v.codec},     {"frames", v.written}, {"presented", v.presented},
                        {"dropped", v.dropped}, {"bytes", v.bytes}};
    if (!v.error.empty()) summary["video"]["error"] = v.error;
  }
  if (session_)
    if (auto s = files::writeAtomically(dir_ + "/session.json", json::formatJson(summary, json::Layout::Block) + "\n"); !s)
      failWith(s.error());
  std::lock_guard lock(mutex_);
  summary_ = summary;
  finished_ = true;
}

void SessionRunner::finish(const std::string& status) {
  if (!finished()) close(status, last_);
}

}  // namespace imp::app
