#include "runtime/app/bench_behavior.hpp"

#include <cstdio>
#include <iostream>

#include "runtime/app/run_setup.hpp"

namespace imp::app {

int benchBehavior(BenchBehaviorArgs& args) {
  auto bc = loadPrototypeBehavior(args.config);
  if (!bc) {
    std::cerr << "imp bench behavior: " << bc.error().message << "\n";
    return 2;
  }
  args.options.progress = [](const std::string& s) { std::fprintf(stderr, "imp bench behavior: %s\n", s.c_str()); };
  auto result = behavior::runBehaviorBench(*bc, args.options);
  if (!result) {
    std::cerr << "imp bench behavior: " << result.error().message << "\n";
    return 1;
  }
  std::cout << (args.json ? result->toJson() : result->table());
  return 0;
}

CLI::App* addBenchBehavior(CLI::App& bench, BenchBehaviorArgs& args) {
  CLI::App* behavior = bench.add_subcommand("behavior", "Event->state latency over the FMU host and the TCP link");
  behavior->add_option("--config", args.config, "Run config whose prototype.behavior is measured")->capture_default_str();
  behavior->add_flag("--json", args.json, "Print the figures as JSON");
  behavior->add_option("--events", args.options.fmuEvents, "Events timed through the FMU host")->capture_default_str()
      ->check(CLI::Range(1, 1'000'000));
  behavior->add_option("--round-trips", args.options.tcpEvents, "Round trips timed over the TCP link")->capture_default_str()
      ->check(CLI::Range(1, 1'000'000));
  return behavior;
}

}  // namespace imp::app
