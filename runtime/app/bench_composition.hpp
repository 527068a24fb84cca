#pragma once
// The parts the benchmarks (runtime/bench/) get from the composition root: the rig and
// the simulated camera from the backends built in, the headless GL context, the haptic
// loop, a prepared frame loop, the scene capture, the haptic calibration's score.
#include <string>

#include "runtime/bench/composition.hpp"
#include "runtime/faults/fault_parts.hpp"

namespace imp::app {

bench::Composition benchComposition();
// The same for the fault matrix (runtime/faults/), with the drivers' parts built in.
faults::FaultParts faultParts();

// The capture `imp bench vhmr` runs when it has no dataset (capture_scene_command.cpp).
int captureSceneInto(const std::string& config, const std::string& out);

}  // namespace imp::app
