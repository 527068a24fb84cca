#pragma once
// One participant's session of a study (dissertation 5.3.3): the tasks presented one
// at a time, each timed from its start until its success condition holds on the
// model's state, its time limit passes or the operator aborts it; the presses the task
// counts as errors counted; marks, answers, user events, model state changes, tracking
// mode changes and dropped frames - all on the one timeline (timeline.hpp).
//
// It runs on the frame loop's thread, once per frame (observe), and takes the
// operator's commands there too (apply), so the model's event queue keeps its one
// producer: the reset events a task sends go out from here.
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "runtime/behavior/behavior.hpp"
#include "runtime/interaction/interaction.hpp"
#include "runtime/study/condition.hpp"
#include "runtime/study/study_file.hpp"
#include "runtime/study/timeline.hpp"

namespace imp::study {

// A state's value by name; nullopt when the model has no such state.
using StateLookup = std::function<std::optional<double>(std::string_view name)>;

struct SessionTask {
  std::string id, instruction;
  std::vector<std::string> resetEvents;  // sent to the model as the task starts
  // True when the task is done; an error value ends nothing but is logged once.
  std::function<Result<bool>(const StateLookup&)> success;
  std::vector<std::string> watchedStates;  // what success reads: logged on the timeline when it changes
  std::string successText;                 // the condition as the study file wrote it (shown live)
  double timeLimitS = 0;                   // 0: none
  std::function<bool(std::string_view control)> isError;  // presses that count as errors
};

struct SessionSetup {
  std::string study, participant, group, prototype, model;
  std::string runConfig;  // the run config the session ran in (`imp replay` runs it again)
  std::vector<SessionTask> tasks;
  StateLabels labels;
  std::vector<Questionnaire> questionnaires;  // what an answer is checked against
  std::vector<MarkerType> markers;            // what a mark's type is checked against
  std::string studyFile;                      // the study file it was set up from
};

// What one frame brings the session.
struct SessionFrame {
  double timeS = 0;         // camera clock since the run's first frame
  std::uint64_t frame = 0;  // the loop's frame index
  std::span<const interaction::InteractionEvent> events;
  const behavior::StateSnapshot* state = nullptr;  // null: no model, or no step yet
  const std::vector<std::string>* stateNames = nullptr;
  const char* trackingMode = nullptr;  // null: nothing tracked
  std::uint64_t droppedTotal = 0;
  std::uint64_t droppedVideo = 0;  // presented frames the session video could not take, so far
};

struct OperatorCommand {
  std::string cmd;  // next-task, abort-task, mark, edit-mark, answer
  std::string note;
  std::string questionnaire, item;
  double value = 0;
  std::string type;      // mark: a marker type of the study (empty: none)
  std::int64_t mark = -1;  // mark: its number (given by whoever queues it); edit-mark: the one corrected
};

// Sends one event to the model by name; its sequence number or why not.
using ModelSender = std::function<Result<std::uint64_t>(std::string_view event)>;

// The running task as of the last frame, for the operator's console (issue 28: "whether its
// success condition holds now"): the condition, its last verdict and the states it reads.
struct TaskProgress {
  std::string task, instruction, condition;
  double elapsedS = 0, timeLimitS = 0;
  int errors = 0;
  // "no", "yes", "waiting" (the model has not yet seen the task's reset events, so the
  // state is the last task's), "none" (no condition) or "error: why".
  std::string successNow = "none";
  std::vector<std::pair<std::string, double>> watched;  // the states the condition reads, now
};

// {task, instruction, condition, elapsed_s, time_limit_s, errors, success_now, states:{name: value}}
json::Json taskProgressJson(const TaskProgress& p);

struct EndedTask {
  std::string task, outcome;  // success, timeout, aborted
  double timeS = 0;
  int errors = 0;
};

class StudySession {
 public:
  // Writes session_start; `tS`/`frame` are the frame the session starts in.
  static Result<StudySession> begin(const std::string& timelinePath, SessionSetup setup, double tS, std::uint64_t frame);

  Status apply(const OperatorCommand& command, const SessionFrame& now, const ModelSender& send);
  Status observe(const SessionFrame& now);
  // The session video's drops up to `now.droppedVideo` not yet on the timeline (observe()
  // does this every frame; the runner once more as the session ends).
  Status logVideoDrops(const SessionFrame& now);
  // Ends a running task as aborted and writes session_end; nothing after it.
  Status end(const std::string& status, const SessionFrame& now);

  bool ended() const { return ended_; }
  bool taskRunning() const { return running_; }
  std::size_t nextTaskIndex() const { return next_; }
  const std::vector<EndedTask>& results() const { return results_; }
  const SessionSetup& setup() const { return setup_; }
  double startS() const { return startS_; }
  // The running task as of the last observe(); nullopt between tasks.
  const std::optional<TaskProgress>& progress() const { return progress_; }
  // Why the timeline is losing lines, while it is (Timeline::failure).
  const std::optional<std::string>& writeFailure() const { return timeline_.failure(); }
  // While it fails: tries the timeline again (its write_failed line), whatever else is written.
  Status retryTimeline(const SessionFrame& now) { return timeline_.retry(now.timeS - startS_, now.frame); }
  json::Json summaryJson(const std::string& status) const;

 private:
  StudySession(Timeline timeline, SessionSetup setup, double startS)
      : timeline_(std::move(timeline)), setup_(std::move(setup)), startS_(startS) {}
  Status write(const SessionFrame& now, std::string_view kind, const json::Json& fields = json::Json::object());
  Status nextTask(const SessionFrame& now, const ModelSender& send);
  Status endTask(const SessionFrame& now, const std::string& outcome);
  Status logEvents(const SessionFrame& now);
  Status logStates(const SessionFrame& now);
  Status checkTask(const SessionFrame& now);
  void noteProgress(const SessionTask& task, const SessionFrame& now, std::string verdict);
  bool watched(const std::string& name) const;
  json::Json stateLine(const std::string& name, double value) const;
  json::Json markLine(const OperatorCommand& c) const;

  Timeline timeline_;
  SessionSetup setup_;
  double startS_ = 0;
  bool ended_ = false;
  bool running_ = false;
  std::size_t next_ = 0;  // the task next-task starts
  double taskStartS_ = 0;
  int taskErrors_ = 0;
  std::uint64_t resetSeq_ = 0;  // success is judged only on states that saw the reset
  bool conditionErrorLogged_ = false;
  std::vector<EndedTask> results_;
  std::optional<TaskProgress> progress_;
  std::vector<double> lastValues_;
  std::string lastTracking_;
  std::uint64_t lastDropped_ = 0, lastDroppedVideo_ = 0;
};

}  // namespace imp::study
