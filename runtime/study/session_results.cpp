#include "runtime/study/session_results.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "runtime/core/json.hpp"
#include "runtime/study/timeline_fields.hpp"

namespace imp::study {
namespace {

using json::Json;
namespace fs = std::filesystem;

// Reads one timeline line by line; `where` is "file:line: " of the line at hand.
class TimelineReader {
 public:
  TimelineReader(const std::string& path, std::vector<std::string>& warnings, const StudyScope& scope)
      : warnings_(warnings), scope_(scope) {
    session_.timelinePath = path;
    session_.id = fs::path(path).parent_path().filename().string();
  }

  Status line(const Json& j, const std::string& where);
  Result<SessionResult> finish(const std::string& path);

 private:
  Status sequence(const Json& j, const std::string& where);
  Status sessionStart(const Json& j, const std::string& where);
  Status taskEnd(const Json& j, const std::string& where);
  Status taskStart(const Json& j, const std::string& where);
  Status answer(const Json& j, const std::string& where);
  bool outOfStudy(const std::string& task, const std::string& where);
  std::optional<std::string> implausibleTime(const std::string& task, double timeS, const Json& end) const;
  Result<bool> answerInStudy(const std::string& questionnaire, const std::string& item, double value,
                             const std::string& where);

  SessionResult session_;
  std::vector<std::string>& warnings_;
  const StudyScope& scope_;
  bool started_ = false;
  std::optional<std::int64_t> lastSeq_;  // the seq of the line before, when it had one
  std::map<std::string, int> running_;  // task -> index: started, not ended yet
  std::map<std::string, int> indexOf_;  // task -> index of its task_start
  std::map<std::string, std::pair<double, std::string>> startT_;  // task -> t of its task_start, and where
};

// The string members `keys` of a line, in their order, or the error of the first that is not.
Result<std::vector<std::string>> stringsAt(const Json& j, std::initializer_list<const char*> keys,
                                           const std::string& where) {
  std::vector<std::string> values;
  for (const char* key : keys) {
    auto value = stringAt(j, key, where);
    if (!value) return std::unexpected(value.error());
    values.push_back(std::move(*value));
  }
  return values;
}

// The outcomes as task_end lines spell them: read and written from this one table.
constexpr std::pair<TaskOutcome, const char*> kOutcomeNames[] = {
    {TaskOutcome::Success, "success"}, {TaskOutcome::Timeout, "timeout"}, {TaskOutcome::Aborted, "aborted"}};

Result<TaskOutcome> outcomeOf(const std::string& text, const std::string& where) {
  for (const auto& [outcome, name] : kOutcomeNames)
    if (text == name) return outcome;
  return fail(ErrorCode::InvalidArgument,
              where + "task_end: outcome '" + text + "' is not one of success, timeout, aborted");
}

Status TimelineReader::sessionStart(const Json& j, const std::string& where) {
  if (started_) return fail(ErrorCode::InvalidArgument, where + "a second session_start in one timeline");
  auto names = stringsAt(j, {"participant", "group"}, where);
  if (!names) return std::unexpected(names.error());
  session_.participant = (*names)[0];
  session_.group = (*names)[1];
  started_ = true;
  return {};
}

// A task the study does not have (a timeline of another study, or edited by hand): its
// lines are said and left out, as analyzeStudy leaves out a session of a group it lacks.
bool TimelineReader::outOfStudy(const std::string& task, const std::string& where) {
  if (!scope_.tasks || std::find(scope_.tasks->begin(), scope_.tasks->end(), task) != scope_.tasks->end())
    return false;
  std::string ids;
  for (const std::string& id : *scope_.tasks) ids += (ids.empty() ? "" : ", ") + id;
  warnings_.push_back(where + "task '" + task + "' is not in the study (" + ids + "): left out of the statistics");
  return true;
}

Status TimelineReader::taskStart(const Json& j, const std::string& where) {
  auto task = stringAt(j, "task", where);
  if (!task) return std::unexpected(task.error());
  auto index = optionalCountAt(j, "index", where);
  if (!index) return std::unexpected(index.error());
  if (outOfStudy(*task, where)) return {};
  indexOf_[*task] = *index >= 0 ? static_cast<int>(*index) : 0;
  running_[*task] = indexOf_[*task];
  startT_.erase(*task);
  // "line 45" of where's "file:45: ", for the message of a task_end it disagrees with.
  const std::size_t colon = where.rfind(':', where.size() - 3);
  if (j.contains("t")) startT_[*task] = {j["t"].get<double>(), "line " + where.substr(colon + 1, where.size() - colon - 3)};
  return {};
}

// Why a task's time cannot be what the line says (issue 30, hostile pass 3, case 4: a
// success after 5000 s of a 120 s task, its lines 6.8 s apart), or nothing.
std::optional<std::string> TimelineReader::implausibleTime(const std::string& task, double timeS,
                                                           const Json& end) const {
  auto seconds = [](double s) { return json::formatJson(json::fixed(s, 3)) + " s"; };
  if (const auto limit = scope_.timeLimits.find(task);
      limit != scope_.timeLimits.end() && timeS > limit->second + kTimeLimitSlackS)
    return "time_s " + seconds(timeS) + " is beyond the task's time limit of " + seconds(limit->second);
  const auto start = startT_.find(task);
  if (start == startT_.end() || !end.contains("t")) return std::nullopt;
  const double span = end["t"].get<double>() - start->second.first;
  if (std::fabs(timeS - span) <= kClockSlackS) return std::nullopt;
  return "time_s " + seconds(timeS) + " disagrees with the timeline's clock: its task_start (" + start->second.second +
         ", t " + seconds(start->second.first) + ") is " + seconds(span) + " before this task_end";
}

// Whether an answer counts: false (with a warning) for an item the study does not have; a
// value off the item's scale is an error, the same check the daemon makes before it queues one.
Result<bool> TimelineReader::answerInStudy(const std::string& questionnaire, const std::string& item, double value,
                                           const std::string& where) {
  if (!scope_.questionnaires) return true;
  auto q = answeredQuestionnaire(*scope_.questionnaires, questionnaire, item);
  if (!q) {
    warnings_.push_back(where + q.error().message + ": left out of the statistics");
    return false;
  }
  if (auto s = checkOnScale(**q, item, value); !s) return fail(ErrorCode::InvalidArgument, where + s.error().message);
  return true;
}

Status TimelineReader::taskEnd(const Json& j, const std::string& where) {
  auto text = stringsAt(j, {"task", "outcome"}, where);
  if (!text) return std::unexpected(text.error());
  const std::string& task = (*text)[0];
  if (outOfStudy(task, where)) return {};
  // An end with no start before it has no time to stand on (issue 30: it was counted, and
  // the task's later start then warned "not ended").
  if (!indexOf_.count(task))
    return fail(ErrorCode::InvalidArgument, where + "task_end of '" + task + "' before its task_start");
  auto outcome = outcomeOf((*text)[1], where);
  if (!outcome) return std::unexpected(outcome.error());
  auto time = numberAt(j, "time_s", where);
  if (!time) return std::unexpected(time.error());
  auto errors = numberAt(j, "errors", where);
  if (!errors) return std::unexpected(errors.error());
  if (*errors != std::floor(*errors))
    return fail(ErrorCode::InvalidArgument, where + "task_end: \"errors\" is not a whole number");
  running_.erase(task);
  if (auto why = implausibleTime(task, *time, j)) {
    warnings_.push_back(where + "task '" + task + "': " + *why + ": left out of the statistics");
    session_.implausible.push_back(task);
    return {};
  }
  const TaskResult result{task, indexOf_[task], *outcome, *time, static_cast<int>(*errors)};
  auto same = [&](const TaskResult& r) { return r.task == task; };
  if (auto it = std::find_if(session_.tasks.begin(), session_.tasks.end(), same); it != session_.tasks.end()) {
    warnings_.push_back(where + "task '" + task + "' ended a second time: the last end counts");
    session_.tasks.erase(it);
  }
  session_.tasks.push_back(result);
  return {};
}

Status TimelineReader::answer(const Json& j, const std::string& where) {
  auto names = stringsAt(j, {"questionnaire", "item"}, where);
  if (!names) return std::unexpected(names.error());
  const std::string &questionnaire = (*names)[0], &item = (*names)[1];
  const auto value = j.find("value");
  if (value == j.end() || !value->is_number()) {
    warnings_.push_back(where + "answer to " + questionnaire + "/" + item +
                        " is not a number: left out of the statistics");
    return {};
  }
  if (!(std::fabs(value->get<double>()) <= kMaxTimelineNumber))
    return fail(ErrorCode::InvalidArgument, where + "answer to " + questionnaire + "/" + item +
                                                ": \"value\" is out of range, a number in [-1e6, 1e6] expected");
  auto inStudy = answerInStudy(questionnaire, item, value->get<double>(), where);
  if (!inStudy) return std::unexpected(inStudy.error());
  if (!*inStudy) return {};
  auto same = [&](const Answer& a) { return a.questionnaire == questionnaire && a.item == item; };
  if (auto it = std::find_if(session_.answers.begin(), session_.answers.end(), same); it != session_.answers.end()) {
    warnings_.push_back(where + "item " + questionnaire + "/" + item + " answered again: the last answer counts");
    session_.answers.erase(it);
  }
  session_.answers.push_back({questionnaire, item, value->get<double>()});
  return {};
}

// Lines are numbered by the writer in the order they were written: a seq that does not
// grow means lines were reordered, copied in or spliced from another session.
Status TimelineReader::sequence(const Json& j, const std::string& where) {
  const auto seq = j.find("seq");
  if (seq == j.end()) return {};
  if (!seq->is_number_integer() || seq->get<std::int64_t>() < 1)
    return fail(ErrorCode::InvalidArgument, where + "\"seq\" is not a whole number >= 1");
  const std::int64_t value = seq->get<std::int64_t>();
  if (lastSeq_ && value <= *lastSeq_)
    return fail(ErrorCode::InvalidArgument, where + "\"seq\" " + std::to_string(value) + " does not follow " +
                                                std::to_string(*lastSeq_) + " of the line before: lines out of order");
  lastSeq_ = value;
  return {};
}

Status TimelineReader::line(const Json& j, const std::string& where) {
  if (!j.is_object())
    return fail(ErrorCode::InvalidArgument, where + "a timeline line is an object, not " + json::kindOf(j));
  if (auto s = sequence(j, where); !s) return s;
  auto kind = stringAt(j, "kind", where);
  if (!kind) return std::unexpected(kind.error());
  if (j.contains("t"))  // the session's clock, that a task's time is checked against
    if (auto t = numberAt(j, "t", where); !t) return std::unexpected(t.error());
  if (*kind == "session_start") return sessionStart(j, where);
  if (!started_) return fail(ErrorCode::InvalidArgument, where + *kind + " before the session_start line");
  if (*kind == "task_start") return taskStart(j, where);
  if (*kind == "task_end") return taskEnd(j, where);
  if (*kind == "answer") return answer(j, where);
  if (*kind == "mark" && j.contains("type") && j["type"].is_string()) {
    const auto task = j.find("task");
    const auto severity = j.find("severity");
    session_.marks.push_back({j["type"].get<std::string>(), task != j.end() && task->is_string() ? task->get<std::string>() : "",
                              severity != j.end() && severity->is_number_integer() ? severity->get<int>() : 0});
    return {};
  }
  if (*kind == "session_end") {
    auto status = stringAt(j, "status", where);
    if (!status) return std::unexpected(status.error());
    session_.endStatus = *status;
  }
  return {};  // the other kinds (events, marks, state ...) carry no result
}

Result<SessionResult> TimelineReader::finish(const std::string& path) {
  if (!started_) return fail(ErrorCode::InvalidArgument, path + ": no session_start line");
  for (const auto& [task, index] : running_) session_.notEnded.push_back(task);
  return std::move(session_);
}

// Tasks that some session has a result for and another has not: said per session.
void reportMissingTasks(StudyResults& study) {
  std::set<std::string> tasks;
  for (const SessionResult& s : study.sessions)
    for (const TaskResult& t : s.tasks) tasks.insert(t.task);
  for (const SessionResult& s : study.sessions) {
    for (const std::string& t : s.notEnded)
      study.warnings.push_back("session " + s.id + ": task '" + t + "' started but not ended: no result");
    for (const std::string& t : tasks)
      if (!s.find(t) && std::find(s.notEnded.begin(), s.notEnded.end(), t) == s.notEnded.end() &&
          std::find(s.implausible.begin(), s.implausible.end(), t) == s.implausible.end())
        study.warnings.push_back("session " + s.id + ": task '" + t + "' never started: no result");
  }
}

}  // namespace

const char* toString(TaskOutcome outcome) {
  for (const auto& [value, name] : kOutcomeNames)
    if (value == outcome) return name;
  return "?";
}

const TaskResult* SessionResult::find(const std::string& task) const {
  for (const TaskResult& t : tasks)
    if (t.task == task) return &t;
  return nullptr;
}

Result<TimelineLines> readTimelineLines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::NotFound, path + ": cannot open");
  TimelineLines t;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto j = json::parseJson(text, path + ":" + std::to_string(number));
    if (!j) {
      if (in.peek() == std::char_traits<char>::eof()) {
        t.tornLastLine = j.error().message;
        t.tornLineNumber = number;
        break;
      }
      return std::unexpected(j.error());
    }
    t.lines.push_back(std::move(*j));
    t.numbers.push_back(number);
  }
  if (in.bad()) return fail(ErrorCode::Io, path + ": read failed");
  return t;
}

Result<SessionResult> readTimeline(const std::string& path, std::vector<std::string>& warnings,
                                   const StudyScope& scope) {
  auto t = readTimelineLines(path);
  if (!t) return std::unexpected(t.error());
  TimelineReader reader(path, warnings, scope);
  for (std::size_t i = 0; i < t->lines.size(); ++i)
    if (auto s = reader.line(t->lines[i], path + ":" + std::to_string(t->numbers[i]) + ": "); !s)
      return std::unexpected(s.error());
  if (!t->tornLastLine.empty())
    warnings.push_back(path + ":" + std::to_string(t->tornLineNumber) +
                       ": torn last line skipped (the session was killed?): " + t->tornLastLine);
  return reader.finish(path);
}

Result<StudyResults> readStudyResults(const std::string& studyDir, const StudyScope& scope) {
  const fs::path sessions = fs::path(studyDir) / "sessions";
  std::error_code ec;
  if (!fs::is_directory(sessions, ec))
    return fail(ErrorCode::NotFound, sessions.string() + ": no such folder (is " + studyDir + " a study folder?)");
  std::vector<fs::path> folders;
  for (const fs::directory_entry& e : fs::directory_iterator(sessions, ec))
    if (e.is_directory()) folders.push_back(e.path());
  if (ec) return fail(ErrorCode::Io, sessions.string() + ": " + ec.message());
  std::sort(folders.begin(), folders.end());
  StudyResults study;
  study.studyDir = studyDir;
  for (const fs::path& folder : folders) {
    const fs::path timeline = folder / "timeline.jsonl";
    if (!fs::exists(timeline, ec)) {
      study.warnings.push_back(folder.string() + ": no timeline.jsonl: not a session, skipped");
      continue;
    }
    auto session = readTimeline(timeline.string(), study.warnings, scope);
    if (!session) return std::unexpected(session.error());
    study.sessions.push_back(std::move(*session));
  }
  if (study.sessions.empty()) return fail(ErrorCode::InvalidArgument, sessions.string() + ": no session timelines");
  reportMissingTasks(study);
  return study;
}

}  // namespace imp::study
