#pragma once
// `imp bench behavior`: how fast a user event shows up as model state, over the FMU host and
// over the TCP link (with the simulator peer on loopback), and that a forced disconnect loses
// no event. Targets (issue 5): event->state p99 <= one FMU step + 1 ms; TCP RTT p99 <= 2 ms;
// events_lost = 0. Benchmarks report; they never assert (the machines are shared).
#include <functional>
#include <string>

#include "runtime/core/behavior_config.hpp"

namespace imp::behavior {

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
  std::size_t samples = 0;
};

struct BehaviorBenchResult {
  double stepSizeMs = 0;  // the configured communication step
  Percentiles fmuStepMs;  // measured: the time fmi2DoStep takes for one such step
  Percentiles eventToStateMs, tcpRttMs;
  std::uint64_t eventsSent = 0, eventsLost = 0, reconnects = 0;
  std::string toJson() const;
  std::string table() const;
};

struct BehaviorBenchOptions {
  int fmuEvents = 200;   // events timed through the FMU host
  int fmuSteps = 2000;   // fmi2DoStep calls timed on their own
  int tcpEvents = 1000;  // round trips timed over the link
  int disconnectEvents = 20;
  std::function<void(const std::string&)> progress;
};

Result<BehaviorBenchResult> runBehaviorBench(const BehaviorConfig& config, const BehaviorBenchOptions& options);

}  // namespace imp::behavior
