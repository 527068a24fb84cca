#pragma once
// A run config as every command and benchmark opens it: from the disk or the embedded
// copy, and the simulated rig's pace set in it.
#include <string>

#include "hal/param_tree.hpp"

namespace imp::config {

// A run config from disk or the embedded copy ("embedded:..."); a missing file is a
// NotFound naming the path.
Result<ParamNode> loadRunConfig(const std::string& path);

// Sets scenario.pace ("fast" or "realtime") of a run config: the simulated rig's clock.
void setPace(ParamNode& config, const std::string& pace);

}  // namespace imp::config
