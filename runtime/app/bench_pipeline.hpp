#pragma once
// `imp bench pipeline [--frames N] [--budget-hz F] [--json]`: the whole frame loop on
// the simulated rig with the compositor, the display replaced by the null one - the
// CPU stages against the budget, rendering (software on llvmpipe) reported beside them.
#include <CLI/CLI.hpp>

#include "runtime/core/config_files.hpp"

namespace imp::app {

struct BenchPipelineArgs {
  std::string config = config::kDefaultConfig;
  std::uint64_t frames = 600;
  double budgetHz = 0;  // 0 = the camera's rate
  bool json = false;
  bool render = true;
  std::string out = "out/bench";
};

CLI::App* addBenchPipeline(CLI::App& bench, BenchPipelineArgs& args);
int benchPipeline(const BenchPipelineArgs& args);

}  // namespace imp::app
