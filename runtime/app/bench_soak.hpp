#pragma once
// `imp bench soak [--frames N] [--json]`: the sim rig in the daemon's configuration - no
// frame count, the behaviour model running and presses flowing into it - for N frames,
// and what grew meanwhile: resident memory, open descriptors, threads, against the
// state after a warm-up. Issue 17's targets: RSS growth <= 1 MB over 100k frames, 0
// events lost.
#include <CLI/CLI.hpp>
#include <string>

#include "runtime/core/config_files.hpp"

namespace imp::app {

struct BenchSoakArgs {
  std::string config = config::kDefaultConfig;
  std::uint64_t frames = 100'000;
  std::uint64_t warmupFrames = 2'000;  // allocations that settle (pools, caches) before the baseline
  bool render = false;                 // llvmpipe would take ~30 ms a frame here
  bool json = false;
};

CLI::App* addBenchSoak(CLI::App& bench, BenchSoakArgs& args);
int benchSoak(const BenchSoakArgs& args);

}  // namespace imp::app
