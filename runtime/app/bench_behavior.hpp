#pragma once
// `imp bench behavior [--json]`: the behaviour link's latency and loss figures (behavior_bench.hpp).
#include <CLI/CLI.hpp>

#include "runtime/behavior/behavior_bench.hpp"
#include "runtime/core/config_files.hpp"

namespace imp::app {

struct BenchBehaviorArgs {
  std::string config = config::kDefaultConfig;
  bool json = false;
  behavior::BehaviorBenchOptions options;
};

CLI::App* addBenchBehavior(CLI::App& bench, BenchBehaviorArgs& args);
int benchBehavior(BenchBehaviorArgs& args);

}  // namespace imp::app
