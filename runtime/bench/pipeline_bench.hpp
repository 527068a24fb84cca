#pragma once
// `imp bench pipeline [--frames N] [--budget-hz F] [--json]`: the whole frame loop on
// the simulated rig with the compositor, the display replaced by the null one - the
// CPU stages against the budget, rendering (software on llvmpipe) reported beside them.
#include <cstdint>
#include <string>

#include "runtime/bench/composition.hpp"
#include "runtime/core/config_files.hpp"

namespace imp::bench {

struct PipelineBenchOptions {
  std::string config = config::kDefaultConfig;
  std::uint64_t frames = 600;
  double budgetHz = 0;  // 0 = the camera's rate
  bool json = false;
  bool render = true;
  std::string out = "out/bench";
};

// Runs the loop and prints the stats (table or JSON); the plot and the JSON go to `out`.
Status runPipelineBench(const PipelineBenchOptions& options, const Composition& composition);

}  // namespace imp::bench
