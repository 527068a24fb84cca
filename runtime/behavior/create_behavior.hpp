#pragma once
// The behaviour backend that the config's `kind` names, the config of a run config's
// prototype, and the one line a run prints of its model.
#include <memory>
#include <string>

#include "runtime/behavior/behavior.hpp"
#include "runtime/core/behavior_config.hpp"

namespace imp::behavior {

// kind fmu -> FmuBehavior (FMU opened and every mapping checked now), kind tcp -> TcpBehavior.
// Not started: call start() when the frame loop is about to run.
Result<std::unique_ptr<Behavior>> createBehavior(const BehaviorConfig& config);

// The `prototype.behavior` section of the run config at `configPath` (disk or embedded:),
// for the commands that run the model alone (bench behavior, sim-peer).
Result<BehaviorConfig> loadPrototypeBehavior(const std::string& configPath);

// "behaviour: running, 512 steps, 3 events sent, 0 lost" (or failed/stopped + reason).
std::string behaviorSummary(const Behavior& b);

}  // namespace imp::behavior
