#pragma once
// The prototype's `behavior:` section out of a run config, for the commands that use it.
#include <memory>
#include <string>

#include "runtime/behavior/behavior.hpp"
#include "runtime/behavior/behavior_config.hpp"

namespace imp::app {

// Loads `configPath` (disk or embedded:) and parses prototype.behavior; errors name file and key.
Result<behavior::BehaviorConfig> loadPrototypeBehavior(const std::string& configPath);

// Starts the behaviour that `config`'s prototype.behavior names, for `imp run`. No section: null.
// A section that fails (bad mapping, missing or broken FMU) is an error for the caller to report;
// the run goes on without behaviour, as the issue asks ("behaviour failed"), rather than stopping.
Result<std::unique_ptr<behavior::Behavior>> startPrototypeBehavior(const ParamNode& config);
// "behaviour: running, 512 steps, 3 events sent, 0 lost" (or failed/stopped + reason).
std::string behaviorSummary(const behavior::Behavior& b);

}  // namespace imp::app
