#pragma once
// The prototype's `behavior:` section out of a run config, for the commands that use it.
#include <string>

#include "runtime/behavior/behavior_config.hpp"

namespace imp::app {

// Loads `configPath` (disk or embedded:) and parses prototype.behavior; errors name file and key.
Result<behavior::BehaviorConfig> loadPrototypeBehavior(const std::string& configPath);

}  // namespace imp::app
