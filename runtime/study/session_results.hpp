#pragma once
// The results of a study's sessions, read off their timelines (README.md: the timeline):
// per session the participant and group of its session_start, its task_end lines and its
// questionnaire answers. A torn last line (a killed session) is skipped with a warning;
// any other line that is not a timeline line is an error naming "file:line".
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"
#include "runtime/study/study_file.hpp"

namespace imp::study {

enum class TaskOutcome { Success, Timeout, Aborted };
const char* toString(TaskOutcome outcome);

struct TaskResult {
  std::string task;
  int index = 0;  // from the task's task_start (1-based); 0 when it had none
  TaskOutcome outcome = TaskOutcome::Success;
  double timeS = 0;
  int errors = 0;
};

struct Answer {
  std::string questionnaire, item;
  double value = 0;
};

// A typed mark (the study file's markers:), the task it fell in ("" outside tasks).
struct MarkResult {
  std::string type, task;
  int severity = 0;
};

struct SessionResult {
  std::string id;  // the session's folder under sessions/
  std::string timelinePath;
  std::string participant, group;
  std::vector<TaskResult> tasks;         // ended tasks, in the order they ended
  std::vector<std::string> notEnded;     // started, never ended: no result
  std::vector<std::string> implausible;  // ended with a time the timeline refutes: warned, no result
  std::vector<Answer> answers;           // the last answer per item
  std::vector<MarkResult> marks;         // typed marks, in timeline order
  std::optional<std::string> endStatus;  // session_end's status; none after a kill

  const TaskResult* find(const std::string& task) const;
};

struct StudyResults {
  std::string studyDir;
  std::vector<SessionResult> sessions;  // by folder name
  std::vector<std::string> warnings;    // "file:line: ..." or "session X: ..."
};

// What the study defines, that each timeline line is checked against where it is read:
// a task or a questionnaire item the study does not have is a warning naming file:line and
// the line is left out of the statistics (as a session of a group the study lacks is);
// an answer off its item's scale is an error naming file:line. Unset: not checked (a study
// folder without a readable study.yaml).
// A task_end's time_s is checked against the study and the timeline itself: past the task's
// time limit (`timeLimits`, by task id) by more than kTimeLimitSlackS, or more than
// kClockSlackS apart from the `t` span of its task_start and task_end lines, it is a warning
// naming file:line and the task is left out of the statistics.
struct StudyScope {
  std::optional<std::vector<std::string>> tasks;
  std::map<std::string, double> timeLimits;
  std::optional<std::vector<Questionnaire>> questionnaires;
};

// A timeout ends a task at the first frame at or past its limit, so its time may pass the
// limit by one frame: 5 s is a frame at 0.2 fps.
inline constexpr double kTimeLimitSlackS = 5;
// time_s and t are both written with 3 decimals from the same clock.
inline constexpr double kClockSlackS = 0.01;

// A timeline's JSON lines with their line numbers (blank lines left out). Lines are appended
// one by one, so only the last can be cut by a kill: a torn last line is left out, its parse
// error in `tornLastLine`; a line that does not parse anywhere else is an error naming file:line.
struct TimelineLines {
  std::vector<json::Json> lines;
  std::vector<int> numbers;  // each line's number in the file, from 1
  std::string tornLastLine;  // empty: none
  int tornLineNumber = 0;
};
Result<TimelineLines> readTimelineLines(const std::string& path);

// One timeline. `warnings` gets what was skipped (a torn last line, a repeated answer).
Result<SessionResult> readTimeline(const std::string& path, std::vector<std::string>& warnings,
                                   const StudyScope& scope = {});
// Every STUDY_DIR/sessions/*/timeline.jsonl; a session folder without one is a warning.
// The tasks some sessions ended and others did not are reported as warnings too.
Result<StudyResults> readStudyResults(const std::string& studyDir, const StudyScope& scope = {});

}  // namespace imp::study
