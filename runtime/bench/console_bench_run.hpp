#pragma once
// `imp bench console [--observers 5] [--seconds 20] [--json]`: an `imp daemon` (this
// binary, /proc/self/exe) with its web console started on the sim rig, a phase without
// observers and one with them on the same daemon (console_bench.hpp), the figures side by
// side on stdout.
#include <string>

#include "runtime/bench/console_bench.hpp"

namespace imp::bench {

struct ConsoleBenchRun {
  std::string config;  // empty: the oven study on the 30 Hz sim rig, rendering off
  std::string out = "out/bench/console";
  int observers = 5;
  double seconds = 20;
  double watchSeconds = 0;  // the observed phase's length; 0: --seconds
  bool json = false;
};

Status runConsoleBench(const ConsoleBenchRun& run);

}  // namespace imp::bench
