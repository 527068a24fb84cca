#pragma once
// The scripted participant of the simulated rig: from the study, the prototype, a group's
// skill and a seed, one session's plan - what the simulated hand, glove switch and knob do
// (a sim run config's `scenario:` section, as YAML text in the format sim_devices/ reads)
// and what the operator does when (next task, marks, questionnaire answers, stop).
//
// Per task: the operator's next-task; the participant reads the instruction (skill read_s),
// then does the task's script - a press moves the fingertip above the button, descends
// until it touches (the micro-switch closes), holds and lifts; a turn moves the hand beside
// the knob and turns the encoder (at knob_detents_per_s, overshooting by a sampled number
// of detents and coming back) - with a slip (a press of one of the task's slips, marked
// by the operator) before a step with probability slip_p; then it lets go, waits for the
// LCD to settle and the operator moves on. Questionnaires are answered before the first
// task (`when: before`) and after the last (`when: after`), then the session stops.
// Deterministic for a seed (its own Box-Muller over mt19937_64, which the standard fixes).
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/product/prototype.hpp"
#include "runtime/study/study_file.hpp"

namespace imp::study {

struct OperatorAction {
  double atS = 0;     // session (scenario) seconds
  std::string cmd;    // next-task, mark, answer, stop-session
  std::string task;   // next-task: the task id; mark: the running task
  std::string note;   // mark
  std::string questionnaire, item;  // answer
  double value = 0;                 // answer
};

// One input the participant makes, for tests and for reading a plan next to its timeline.
struct PlannedInput {
  double atS = 0;     // the switch closes / the turn starts
  std::string task, control;
  int detents = 0;    // turns: the net detents (overshoot not counted)
  bool slip = false;
};

struct ParticipantPlan {
  std::string scenarioYaml;  // a sim run config's `scenario:` section
  std::vector<OperatorAction> operatorActions;  // in time order
  std::vector<PlannedInput> inputs;             // in time order
  double durationS = 0;                         // the session ends by then (the stop-session + a margin)
};

Result<ParticipantPlan> planParticipant(const Study& study, const product::Prototype& prototype, const Skill& skill,
                                        std::uint64_t seed);

}  // namespace imp::study
