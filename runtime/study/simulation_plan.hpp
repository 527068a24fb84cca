#pragma once
// `imp study simulate`'s plan (dissertation ch. 5 on the simulated rig): the study file's
// scripted participants (simulate:), N per group, each with the scenario its simulated hand
// follows and the session its operator runs (STUDY_DIR/sim/<id>.scenario.yaml and
// .session.yaml), for an `imp run` of its own.
#include <cstdint>
#include <string>
#include <vector>

#include "hal/result.hpp"
#include "runtime/study/study_file.hpp"

namespace imp::study {

// One participant's run: its base run config with the two files over its sections.
struct SimulatedParticipant {
  std::string id, group, baseConfig, scenario, session, outDir;
  double simulatedS = 0;
  std::uint64_t frames = 0;  // a bound: the session's stop ends the run before
};

struct SimulationChoices {
  int perGroup = 0;  // 0: the study's participants_per_group
  bool raw = false, video = true;
};

// Every participant planned and its two files written under `studyDir`/sim.
Result<std::vector<SimulatedParticipant>> planSimulation(const Study& study, const SimulationChoices& choices,
                                                         const std::string& studyDir);

}  // namespace imp::study
