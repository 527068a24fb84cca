#pragma once
// `imp bench faults [--json] [--only NAME]`: issue 17's fault matrix - each fault injected on
// the simulated rig, and whether the station recovered, how fast, and what it lost.
#include <CLI/CLI.hpp>
#include <string>

#include "runtime/core/config_files.hpp"

namespace imp::app {

struct BenchFaultsArgs {
  std::string config = config::kDefaultConfig;
  std::string only;  // run only the rows whose name contains this
  bool json = false;
};

CLI::App* addBenchFaults(CLI::App& bench, BenchFaultsArgs& args);
int benchFaults(const BenchFaultsArgs& args);

}  // namespace imp::app
