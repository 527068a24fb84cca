#pragma once
// The composition root's part of the haptic loop: a run config's `haptics:` section on
// the rig's haptic device, with the time it ticks on - in lockstep with the simulated
// clock for the simulated arm in fast pace (deterministic runs and tests), else the
// monotonic clock.
#include <memory>

#include "hal/param_tree.hpp"
#include "runtime/haptics/haptic_loop.hpp"
#include "runtime/pipeline/haptic_calibration_run.hpp"
#include "runtime/pipeline/rig.hpp"

namespace imp::sim {
class SimClock;
}

namespace imp::app {

// Null (and no error) when the config has no `haptics:` section. With one but no device
// that renders force (a null haptic device), a warning and null: the frames run on.
Result<std::shared_ptr<haptics::HapticLoop>> makeHapticLoop(const ParamNode& config, pipeline::Rig& rig,
                                                            haptics::LoopSeams seams = {});

// The simulated clock when the rig's haptic device is the simulated arm in fast pace
// (whoever reads the device then moves the time on); else null.
std::shared_ptr<sim::SimClock> fastSimClock(pipeline::Rig& rig);

// How a tool's reads of the rig's haptic device are paced (haptic_calibration_run.hpp):
// moving the simulated clock itself where fastSimClock is set, else on the wall clock.
pipeline::PaceTo simPace(pipeline::Rig& rig);

// The time a haptic loop on this rig ticks on (see above).
std::shared_ptr<haptics::TimeSource> hapticTime(pipeline::Rig& rig);

}  // namespace imp::app
