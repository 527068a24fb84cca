#pragma once
// From a study file to what a session runs: the tasks with their success conditions
// compiled and checked against the model's states, their reset events against the
// model's events, the error rules, the state labels.
#include <string>

#include "runtime/behavior/behavior.hpp"
#include "runtime/study/session.hpp"

namespace imp::study {

// `model` may be null (no behaviour: tasks end by time limit or the operator only);
// `group` must be one of the study's groups.
Result<SessionSetup> loadSessionSetup(const std::string& studyFile, const std::string& participant,
                                             const std::string& group, const behavior::Behavior* model);

}  // namespace imp::study
