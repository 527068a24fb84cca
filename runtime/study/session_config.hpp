#pragma once
// The `session:` section of a run config, or `imp run --study ... --participant ...`:
// which study, who, where the session's folder goes, what is recorded, and - for a
// simulated study - the operator's commands at their times.
//
//   session:
//     study: ../studies/oven-usability.yaml   # relative to this file
//     participant: A01
//     group: A
//     dir: studies/oven-usability              # STUDY_DIR (relative: to the run's --out); default: the study's name
//     video: true                              # left.mp4, right.mp4 (the run config's `video:` says how)
//     raw: false                               # also raw/ (frames + inputs) for `imp replay`
//     operator:                                # at session seconds; cmd: next-task, abort-task, mark, answer, stop-session
//       - {at: 1.0, cmd: next-task}
//       - {at: 20.0, cmd: mark, note: "asks where the grill is"}
//       - {at: 80.0, cmd: answer, questionnaire: satisfaction, item: easiness, value: 4}
//       - {at: 90.0, cmd: stop-session}
#include <optional>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"
#include "runtime/study/session_runner.hpp"

namespace imp::study {

struct SessionConfig {
  std::string studyFile;  // resolved
  std::string participant, group;
  std::string studyDir;   // as given; resolved against the run's output folder by the caller
  bool video = true, raw = false;
  std::vector<ScheduledCommand> schedule;
  std::string model;  // what runs the product ("fmu /path/oven.fmu"), for the timeline; set by the caller
  std::string where;  // "file:line: session", for errors found later (an unknown group)
};

// nullopt: the run config has no `session:`.
Result<std::optional<SessionConfig>> readSessionConfig(const ParamNode& runConfig);

// "fmu /path/oven.fmu" or "tcp 127.0.0.1:25000" for a run config's prototype.behavior; "none".
std::string modelOf(const ParamNode& runConfig);

// A participant id becomes a folder name: 1 to 64 bytes, no '/', no control characters, not hidden.
bool validParticipantId(const std::string& id);

}  // namespace imp::study
