#pragma once
// `imp bench haptics [--json]`: the haptic loop on the simulated arm in real time, with
// the frame loop (tracking, compositing on the null display) running beside it. Two
// runs: a randomized one (the hand pulls the stylus to random places, through the desk,
// against the hot mixer and the virtual objects) for the servo's periods, the physics'
// steps, force-limit violations and penetration; then one with stalls injected into
// servo ticks and physics steps, for how soon the force is zero after each. The randomized
// run is repeated (--repeats, the same hand), and the figures' min/median/max printed.
#include <string>

#include "runtime/bench/composition.hpp"
#include "runtime/core/config_files.hpp"

namespace imp::bench {

struct HapticsBenchOptions {
  std::string config = std::string(config::kEmbeddedPrefix) + "sim/haptic-demo.yaml";
  double durationS = 60;
  int stalls = 10;  // injected in the second run, half in the servo, half in the physics
  int repeats = 3;  // randomized runs, the same seed: the spread of their figures is the machine's
  unsigned seed = 1;
  bool json = false;
  std::string out = "out/bench";
};

// Both runs and the calibration's score; the figures (table or JSON) on stdout, the
// servo period histogram in `out`.
Status runHapticsBench(const HapticsBenchOptions& options, const Composition& composition);

}  // namespace imp::bench
