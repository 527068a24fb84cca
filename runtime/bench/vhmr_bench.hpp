#pragma once
// `imp bench vhmr [--json]` (issue 14): the haptic desk on the simulated rig with the
// device erased. The background is captured first (`imp capture-scene` on the capture
// config, or --dataset), then each frame runs what the frame loop would - tracking, hand
// segmentation, the device mask from the haptic state, the mask algebra, the compositor's
// IBR, tool and hand passes - and only afterwards is the result scored against the
// simulator's truth (the no-device view and the device silhouette), which no stage reads.
//
// S comes as the frame loop gets it: from the config's haptic loop (`haptics:`, run in
// lockstep with the simulated camera), whose physics holds the virtual pen on the desk
// while the too weak device lets the hand sink on; without one, S = 0.
#include <string>

#include "runtime/bench/composition.hpp"

namespace imp::bench {

struct VhmrBenchOptions {
  std::string config = "embedded:sim/vhmr.yaml";
  std::string captureConfig = "embedded:sim/vhmr-capture.yaml";
  std::string dataset;  // empty: captured into OUT/scene (kept and reused there)
  std::string out = "out/bench-vhmr";
  int frames = 200;  // enough for a p99 that is not just the worst frame
  int warmup = 10;   // tracked frames scored but not timed
  std::string platform = "auto";
  bool json = false;
};

// Runs the bench and prints its table (or its figures as JSON) on stdout, the PNGs in `out`.
Status runVhmrBench(const VhmrBenchOptions& options, const Composition& composition);

}  // namespace imp::bench
