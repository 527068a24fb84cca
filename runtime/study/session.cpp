#include "runtime/study/session.hpp"

#include <cmath>

namespace imp::study {
namespace {

const char* eventType(interaction::InteractionEvent::Type type) {
  using T = interaction::InteractionEvent::Type;
  switch (type) {
    case T::ButtonPressed: return "press";
    case T::ButtonReleased: return "release";
    case T::KnobRotated: return "knob";
  }
  return "?";
}

bool integral(double v) { return std::isfinite(v) && v == std::floor(v); }

}  // namespace

Result<StudySession> StudySession::begin(const std::string& timelinePath, SessionSetup setup, double tS,
                                         std::uint64_t frame) {
  auto timeline = Timeline::open(timelinePath);
  if (!timeline) return std::unexpected(timeline.error());
  StudySession session(std::move(*timeline), std::move(setup), tS);
  const SessionSetup& s = session.setup_;
  SessionFrame now;
  now.timeS = tS;
  now.frame = frame;
  if (auto w = session.write(now, "session_start", {{"study", s.study}, {"participant", s.participant},
                                                    {"group", s.group}, {"prototype", s.prototype}, {"model", s.model},
                                                    {"run_config", s.runConfig},
                                                    {"tasks", s.tasks.size()}});
      !w)
    return std::unexpected(w.error());
  return session;
}

Status StudySession::write(const SessionFrame& now, std::string_view kind, const json::Json& fields) {
  return timeline_.write(now.timeS - startS_, now.frame, kind, fields);
}

Status StudySession::apply(const OperatorCommand& c, const SessionFrame& now, const ModelSender& send) {
  if (ended_) return fail(ErrorCode::InvalidState, "the session has ended");
  // The command whole, so that `imp replay` can give it again at the same moment.
  json::Json line = {{"cmd", c.cmd}};
  if (!c.note.empty()) line["note"] = c.note;
  if (c.cmd == "answer") line.update({{"questionnaire", c.questionnaire}, {"item", c.item}, {"value", json::number(c.value)}});
  if (!c.type.empty()) line["type"] = c.type;
  if (c.mark >= 0) line["mark"] = c.mark;
  if (auto s = write(now, "operator", line); !s) return s;
  if (c.cmd == "next-task") return nextTask(now, send);
  if (c.cmd == "abort-task") {
    if (!running_) return fail(ErrorCode::InvalidState, "abort-task: no task is running");
    return endTask(now, "aborted");
  }
  if (c.cmd == "mark") return write(now, "mark", markLine(c));
  // A note is never rewritten: its correction is a line of its own, naming the mark.
  if (c.cmd == "edit-mark") return write(now, "mark_note", {{"mark", c.mark}, {"note", c.note}});
  if (c.cmd == "answer")
    return write(now, "answer", {{"questionnaire", c.questionnaire}, {"item", c.item}, {"value", json::number(c.value)}});
  return fail(ErrorCode::InvalidArgument, "unknown session command '" + c.cmd + "' (next-task, abort-task, mark, edit-mark, answer)");
}

// A mark with its type's label and severity copied in, so the timeline reads alone; the
// task it falls in, for the report's counts per task.
json::Json StudySession::markLine(const OperatorCommand& c) const {
  json::Json line = json::Json::object();
  if (c.mark >= 0) line["mark"] = c.mark;
  if (const MarkerType* m = findMarkerType(setup_.markers, c.type))
    line.update({{"type", m->id}, {"label", m->label}, {"severity", m->severity}});
  line["task"] = running_ ? json::Json(setup_.tasks[next_ - 1].id) : json::Json(nullptr);
  line["note"] = c.note;
  return line;
}

// A task still running when the operator moves on ends as aborted: the operator decided.
Status StudySession::nextTask(const SessionFrame& now, const ModelSender& send) {
  if (running_)
    if (auto s = endTask(now, "aborted"); !s) return s;
  if (next_ >= setup_.tasks.size())
    return fail(ErrorCode::InvalidState, "next-task: all " + std::to_string(setup_.tasks.size()) + " tasks are done");
  const SessionTask& task = setup_.tasks[next_];
  resetSeq_ = 0;
  for (const std::string& event : task.resetEvents) {
    if (!send) break;
    auto seq = send(event);
    if (!seq) return fail(seq.error().code, "task '" + task.id + "': reset event '" + event + "': " + seq.error().message);
    resetSeq_ = *seq;
  }
  running_ = true;
  taskStartS_ = now.timeS;
  taskErrors_ = 0;
  conditionErrorLogged_ = false;
  ++next_;
  return write(now, "task_start", {{"task", task.id}, {"index", next_}, {"instruction", task.instruction}});
}

Status StudySession::endTask(const SessionFrame& now, const std::string& outcome) {
  const SessionTask& task = setup_.tasks[next_ - 1];
  running_ = false;
  progress_.reset();
  EndedTask r{task.id, outcome, now.timeS - taskStartS_, taskErrors_};
  results_.push_back(r);
  if (auto s = write(now, "task_end",
                     {{"task", r.task}, {"outcome", r.outcome}, {"time_s", json::fixed(r.timeS, 3)}, {"errors", r.errors}});
      !s)
    return s;
  return timeline_.sync();  // a task's result is what the study is for
}

// A line that does not go down (a full disk) stops nothing else: the errors are counted,
// the task checked and its result kept for session.json; the first failure is returned.
Status StudySession::observe(const SessionFrame& now) {
  if (ended_) return {};
  Status first = logEvents(now);
  auto keep = [&first](Status s) {
    if (first && !s) first = std::move(s);
  };
  keep(logStates(now));
  if (now.trackingMode != nullptr && lastTracking_ != now.trackingMode) {
    lastTracking_ = now.trackingMode;
    keep(write(now, "tracking", {{"mode", lastTracking_}}));
  }
  if (now.droppedTotal > lastDropped_) {
    const std::uint64_t n = now.droppedTotal - lastDropped_;
    lastDropped_ = now.droppedTotal;
    keep(write(now, "dropped", {{"frames", n}}));
  }
  keep(logVideoDrops(now));
  keep(checkTask(now));
  return first;
}

// Frames shown but not in the video (the encoder or the read-back was behind).
Status StudySession::logVideoDrops(const SessionFrame& now) {
  if (ended_ || now.droppedVideo <= lastDroppedVideo_) return {};
  const std::uint64_t n = now.droppedVideo - lastDroppedVideo_;
  lastDroppedVideo_ = now.droppedVideo;
  return write(now, "dropped_video", {{"frames", n}});
}

Status StudySession::logEvents(const SessionFrame& now) {
  using T = interaction::InteractionEvent::Type;
  const SessionTask* task = running_ ? &setup_.tasks[next_ - 1] : nullptr;
  Status first;
  for (const interaction::InteractionEvent& ev : now.events) {
    json::Json line = {{"control", std::string(ev.id())}, {"type", eventType(ev.type)}};
    if (ev.type == T::KnobRotated) line["value"] = json::fixed(ev.angleRad * 180.0 / M_PI, 2);
    line["task"] = task ? json::Json(task->id) : json::Json(nullptr);
    Status s = write(now, "user_event", line);
    if (first && !s) first = std::move(s);
    if (task == nullptr || ev.type != T::ButtonPressed || !task->isError || !task->isError(ev.id())) continue;
    ++taskErrors_;
    s = write(now, "error", {{"task", task->id}, {"control", std::string(ev.id())}});
    if (first && !s) first = std::move(s);
  }
  return first;
}

bool StudySession::watched(const std::string& name) const {
  if (setup_.labels.count(name) != 0) return true;
  for (const SessionTask& t : setup_.tasks)
    for (const std::string& w : t.watchedStates)
      if (w == name) return true;
  return false;
}

json::Json StudySession::stateLine(const std::string& name, double value) const {
  json::Json line = {{"name", name}, {"value", json::number(value)}};
  if (auto l = setup_.labels.find(name); l != setup_.labels.end() && integral(value))
    if (auto v = l->second.find(static_cast<int>(value)); v != l->second.end()) line["label"] = v->second;
  return line;
}

// Discrete states (whole values) and those a condition reads or a label names: a
// cavity temperature changing every model step would bury the timeline.
Status StudySession::logStates(const SessionFrame& now) {
  if (now.state == nullptr || now.stateNames == nullptr) return {};
  const std::vector<double>& values = now.state->values;
  const bool first = lastValues_.size() != values.size();
  for (std::size_t i = 0; i < values.size() && i < now.stateNames->size(); ++i) {
    const double v = values[i];
    if (!first && (v == lastValues_[i] || (std::isnan(v) && std::isnan(lastValues_[i])))) continue;
    const std::string& name = (*now.stateNames)[i];
    if (!first && !(integral(v) && integral(lastValues_[i])) && !watched(name)) continue;
    if (auto s = write(now, "state", stateLine(name, v)); !s) return s;
  }
  lastValues_ = values;
  return {};
}

Status StudySession::checkTask(const SessionFrame& now) {
  if (!running_) return {};
  const SessionTask& task = setup_.tasks[next_ - 1];
  std::string verdict = task.success ? "waiting" : "none";
  if (task.success && now.state != nullptr && now.stateNames != nullptr && now.state->lastEventSeq >= resetSeq_) {
    const StateLookup lookup = [&](std::string_view name) -> std::optional<double> {
      for (std::size_t i = 0; i < now.stateNames->size() && i < now.state->values.size(); ++i)
        if ((*now.stateNames)[i] == name) return now.state->values[i];
      return std::nullopt;
    };
    auto done = task.success(lookup);
    verdict = !done ? "error: " + done.error().message : *done ? "yes" : "no";
    if (done && *done) return endTask(now, "success");
    if (!done && !conditionErrorLogged_) {
      conditionErrorLogged_ = true;
      if (auto s = write(now, "mark", {{"note", "success condition: " + done.error().message}}); !s) return s;
    }
  }
  if (task.timeLimitS > 0 && now.timeS - taskStartS_ >= task.timeLimitS) return endTask(now, "timeout");
  noteProgress(task, now, std::move(verdict));
  return {};
}

json::Json taskProgressJson(const TaskProgress& p) {
  json::Json states = json::Json::object();
  for (const auto& [name, value] : p.watched) states[name] = json::fixed(value, 3);
  return {{"task", p.task},
          {"instruction", p.instruction},
          {"condition", p.condition.empty() ? json::Json(nullptr) : json::Json(p.condition)},
          {"elapsed_s", json::fixed(p.elapsedS, 1)},
          {"time_limit_s", p.timeLimitS > 0 ? json::fixed(p.timeLimitS, 1) : json::Json(nullptr)},
          {"errors", p.errors},
          {"success_now", p.successNow},
          {"states", states}};
}

// Every frame on the loop's thread: the task's texts are copied once, as the task starts; each
// frame only the figures and the verdict change, in buffers kept from the last frame.
void StudySession::noteProgress(const SessionTask& task, const SessionFrame& now, std::string verdict) {
  if (!progress_ || progress_->task != task.id)
    progress_ = TaskProgress{task.id, task.instruction, task.successText, 0, task.timeLimitS, 0, {}, {}};
  TaskProgress& p = *progress_;
  p.elapsedS = now.timeS - taskStartS_;
  p.errors = taskErrors_;
  p.successNow = std::move(verdict);
  p.watched.clear();
  if (now.state != nullptr && now.stateNames != nullptr)
    for (const std::string& name : task.watchedStates)
      for (std::size_t i = 0; i < now.stateNames->size() && i < now.state->values.size(); ++i)
        if ((*now.stateNames)[i] == name) p.watched.emplace_back(name, now.state->values[i]);
}

Status StudySession::end(const std::string& status, const SessionFrame& now) {
  if (ended_) return {};
  if (running_)
    if (auto s = endTask(now, "aborted"); !s) return s;
  ended_ = true;
  if (auto s = write(now, "session_end", {{"status", status}}); !s) return s;
  return timeline_.sync();
}

json::Json StudySession::summaryJson(const std::string& status) const {
  json::Json tasks = json::Json::array();
  for (const EndedTask& r : results_)
    tasks.push_back({{"task", r.task}, {"outcome", r.outcome}, {"time_s", json::fixed(r.timeS, 3)}, {"errors", r.errors}});
  return {{"study", setup_.study}, {"participant", setup_.participant}, {"group", setup_.group},
          {"status", status},      {"tasks_done", results_.size()},     {"tasks_total", setup_.tasks.size()},
          {"timeline", timeline_.path()}, {"tasks", tasks}};
}

}  // namespace imp::study
