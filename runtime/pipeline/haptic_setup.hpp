#pragma once
// A run config's `haptics:` section on the rig's haptic device, with the time it ticks
// on: in lockstep with the device's stepped clock where its backend offers one (the
// simulated arm in fast pace: deterministic runs and tests), else the monotonic clock.
#include <functional>
#include <memory>

#include "hal/param_tree.hpp"
#include "hal/stepped_clock.hpp"
#include "runtime/haptics/haptic_loop.hpp"
#include "runtime/pipeline/rig.hpp"

namespace imp::pipeline {

// Null (and no error) when the config has no `haptics:` section. With one but no device
// that renders force (a null haptic device), a warning and null: the frames run on.
Result<std::shared_ptr<haptics::HapticLoop>> makeHapticLoop(const ParamNode& config, Rig& rig,
                                                            haptics::LoopSeams seams = {});

// The clock the rig's haptic reads move (hal/stepped_clock.hpp); null for a real device or
// the simulated arm in realtime pace.
std::shared_ptr<SteppedClock> steppedHapticClock(Rig& rig);

// Moves the stepped clock to `sinceStartS` seconds after the first call; empty where the
// rig has none, and the reads wait for the wall clock instead.
using PaceTo = std::function<void(double sinceStartS)>;
PaceTo hapticPace(Rig& rig);

// The time a haptic loop on this rig ticks on (see above).
std::shared_ptr<haptics::TimeSource> hapticTime(Rig& rig);

}  // namespace imp::pipeline
