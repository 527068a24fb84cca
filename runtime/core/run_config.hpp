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

// The run config's display replaced by the null one (frames are made and dropped): for
// the benchmarks and the tests that time the loop, not a screen.
Status useNullDisplay(ParamNode& config);

// The run config with a replay's devices (`imp replay`): frames, switch and knob from the
// recording in `raw` (at the camera's pace when `realtime`), no haptic device, nothing displayed.
Status useRecordedDevices(ParamNode& config, const std::string& raw, bool realtime);

}  // namespace imp::config
