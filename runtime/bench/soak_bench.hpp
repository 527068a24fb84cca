#pragma once
// `imp bench soak [--frames N] [--json]`: the sim rig in the daemon's configuration - no
// frame count, the behaviour model running and presses flowing into it - for N frames,
// and what grew meanwhile: resident memory, open descriptors, threads, against the
// state after a warm-up, sampled while the loop runs. With `session`, what the daemon
// runs beside its loop too (soak_session.hpp). Issue 17's targets: RSS growth <= 1 MB over
// 100k frames, 0 events lost.
#include <cstdint>
#include <string>

#include "runtime/bench/composition.hpp"
#include "runtime/core/config_files.hpp"

namespace imp::bench {

struct SoakBenchOptions {
  std::string config = config::kDefaultConfig;
  std::uint64_t frames = 100'000;
  std::uint64_t warmupFrames = 2'000;  // allocations that settle (pools, caches) before the baseline
  bool render = false;                 // llvmpipe would take ~30 ms a frame here
  bool session = false;                // the daemon's session desk, control server and a polling client too
  bool json = false;
};

// Runs the soak and prints its figures (table or JSON) on stdout.
Status runSoakBench(const SoakBenchOptions& options, const Composition& composition);

}  // namespace imp::bench
