#pragma once
// The one call the composition root needs: the backend that the config's `kind` names.
#include <memory>

#include "runtime/behavior/behavior.hpp"
#include "runtime/core/behavior_config.hpp"

namespace imp::behavior {

// kind fmu -> FmuBehavior (FMU opened and every mapping checked now), kind tcp -> TcpBehavior.
// Not started: call start() when the frame loop is about to run.
Result<std::unique_ptr<Behavior>> createBehavior(const BehaviorConfig& config);

}  // namespace imp::behavior
