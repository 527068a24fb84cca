#pragma once
// `imp bench vision [--json]`: the hand pipeline's figures on the simulated rig's
// scripted presses - segmentation (table vs the naive formula vs OpenCV HSV +
// inRange), fingertip search (window vs full frame), fingertip error against
// ground truth, and whether every press gave the right button event.
#include <cstdint>
#include <string>

#include "runtime/bench/composition.hpp"
#include "runtime/core/config_files.hpp"

namespace imp::bench {

struct VisionBenchOptions {
  std::string config = config::kDefaultConfig;
  std::uint64_t frames = 0;  // 0 = the config's run.frames
  bool json = false;
};

// Runs the bench on the rig the config names and prints its table (or JSON) on stdout.
Status runVisionBench(const VisionBenchOptions& options, const Composition& composition);

}  // namespace imp::bench
