#pragma once
// The study file (dissertation 5.3.3): the product under test, the groups, the tasks with
// their success conditions, the questionnaires and, for the simulated rig, the scripted
// participants of each group. One YAML file; every error names file:line and the key.
//
//   study: oven-usability
//   prototype: ../prototypes/oven.yaml      # relative to this file; parsed as `imp run` parses it
//   groups: [{id: A, name: real product}, {id: B, name: virtual reality}, {id: C, name: mixed reality}]
//   participants: {A: [A01, A02], C: [C01]} # optional: the ids expected per group (unique in the study)
//   state_labels:                           # integer states shown and compared by name
//     mode: {0: idle, 1: setting, 2: cooking, 3: paused, 4: done}
//   tasks:                                  # presented one at a time, in this order
//     - id: t2                              # unique
//       title: Grill a toast
//       instruction: "Grill the toast for 5 minutes 30 seconds."
//       reset: [stop, stop]                 # model events sent before the task (back to idle)
//       success: 'mode == "cooking" and function == "grill" and timer >= 320'   # condition.hpp
//       time_limit_s: 180                   # > 0
//       errors: {any_except: [grill, timer_knob, start]}   # or {only: [stop, clock]}: presses counted as errors
//       script:                             # what a simulated participant does, in order
//         - {press: grill}                  # a button of the prototype
//         - {turn: timer_knob, detents: 33} # a knob, signed detents (+ clockwise)
//         - {press: start}
//       slips: [light, power_up]            # buttons a simulated participant may press by mistake
//   markers: [{id: slip, label: Slip, colour: "#e0a030", severity: 2}]   # marker_types.hpp
//   questionnaires:
//     - {id: satisfaction, when: after, scale: {min: 0, max: 5, labels: {0: poor, 5: excellent}},   # when: before | after
//        items: [{id: easiness, text: "Easiness of task"}]}       # item ids unique in the study
//   simulate:                               # optional: the scripted participants (participant_script.hpp)
//     run_config: ../sim/oven-study.yaml    # the sim rig, board, vision each one runs on (`imp study simulate`)
//     participants_per_group: 10
//     seed: 1
//     skills:                               # per group; [mean, sd] pairs are sampled normally, clamped
//       A: {read_s: [4, 1], step_s: [1.5, 0.4], slip_p: 0.1, knob_overshoot_detents: [2, 1],
//           knob_detents_per_s: 6, answers: {easiness: [4.0, 0.67]}}   # answers: item -> [mean, sd]
//
// Checked against the prototype: task controls (script, slips, errors) are its controls of
// the right kind, reset events are its model's events, state_labels and success conditions
// name its model's states (where the prototype declares `behavior.states`).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"
#include "runtime/core/product/prototype.hpp"
#include "runtime/study/condition.hpp"
#include "runtime/study/marker_types.hpp"

namespace imp::study {

struct Group {
  std::string id, name;
};

struct ScriptStep {
  enum class Kind { Press, Turn } kind = Kind::Press;
  std::string control;
  int detents = 0;  // turns: signed, + clockwise
};

// Which presses a task counts as errors.
struct ErrorRule {
  enum class Kind { AnyExcept, Only } kind = Kind::AnyExcept;
  std::vector<std::string> controls;
  bool isError(std::string_view control) const;
};

struct Task {
  std::string id, title, instruction;
  std::vector<std::string> reset;
  Condition success;
  double timeLimitS = 0;
  ErrorRule errors;
  std::vector<ScriptStep> script;
  std::vector<std::string> slips;
  std::string where;  // "file:line: tasks[1]"
};

struct QuestionItem {
  std::string id, text;
};

struct Questionnaire {
  enum class When { Before, After } when = When::After;
  std::string id;
  double scaleMin = 0, scaleMax = 5;
  std::map<double, std::string> scaleLabels;  // scale: {labels: {0: "never", 5: "always"}}: points on the scale
  std::vector<QuestionItem> items;
};

// A normally distributed quantity, [mean, sd].
struct Spread {
  double mean = 0, sd = 0;
};

// A group's scripted participant: how long it reads an instruction, moves between
// controls, how often it slips, how it turns the knob and how it answers.
struct Skill {
  Spread readS{4, 1}, stepS{1.5, 0.4};
  double slipP = 0;
  Spread knobOvershootDetents{0, 0};
  double knobDetentsPerS = 6;
  std::map<std::string, Spread, std::less<>> answers;  // item id -> answer
};

struct Simulation {
  std::string runConfig;  // the run config each participant runs in (its scenario and session replaced)
  int participantsPerGroup = 10;
  std::uint64_t seed = 1;
  std::map<std::string, Skill, std::less<>> skills;  // group id -> skill
};

struct Study {
  std::string name;
  std::string file;           // the study file
  std::string prototypeFile;  // resolved path
  product::Prototype prototype;
  std::vector<Group> groups;
  std::map<std::string, std::vector<std::string>, std::less<>> participants;  // group -> expected ids
  StateLabels stateLabels;
  std::vector<Task> tasks;
  std::vector<Questionnaire> questionnaires;
  std::vector<MarkerType> markers;
  std::optional<Simulation> simulate;

  const Task* task(std::string_view id) const;
  const Group* group(std::string_view id) const;
  // The label of an integer state's value, when the study names it.
  std::optional<std::string> label(std::string_view state, double value) const;
};

Result<Study> loadStudy(const std::string& path);
// An answer as a session may take it: a questionnaire and item of the study, a value on
// the questionnaire's scale (issue 30: the daemon queued 99, -1e308 and unknown ids).
// The daemon refuses any of them; the report (session_results.cpp) leaves an answer to an
// unknown item out with a warning but stops at a value off the scale, hence the two parts.
Result<const Questionnaire*> answeredQuestionnaire(const std::vector<Questionnaire>& questionnaires,
                                                   const std::string& questionnaire, const std::string& item);
// "answer: value 99 is outside the scale 0..5 of satisfaction.easiness"
Status checkOnScale(const Questionnaire& q, const std::string& item, double value);
Status checkAnswer(const std::vector<Questionnaire>& questionnaires, const std::string& questionnaire,
                   const std::string& item, double value);
// The questionnaires: section alone, as parseStudy checks it: what `imp study report` reads
// of STUDY_DIR/study.yaml, a copy whose prototype path need not resolve where it lies.
Result<std::vector<Questionnaire>> parseQuestionnaireSection(const ParamNode& root);
// `root` is a loaded study file; its prototype path resolves against root.file().
Result<Study> parseStudy(const ParamNode& root);

}  // namespace imp::study
