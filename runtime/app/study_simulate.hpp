#pragma once
// `imp study simulate STUDY_FILE`: the whole study on the simulated rig with no manual
// step - the study file's scripted participants (simulate:), N per group, each a session
// of its own `imp run` (two at a time on two cores), their timelines and videos in
// STUDY_DIR/sessions/, then the report of `imp study report`.
#include "runtime/app/command.hpp"

namespace imp::app {

Command addStudySimulateCommand(CLI::App& studyGroup);

}  // namespace imp::app
