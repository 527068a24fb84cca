#include "runtime/app/bench_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "runtime/app/behavior_setup.hpp"
#include "runtime/behavior/behavior_bench.hpp"
#include "runtime/config/config_files.hpp"

namespace imp::app {

namespace {

struct BenchArgs {
  std::string config = config::kDefaultConfig;
  bool json = false;
  behavior::BehaviorBenchOptions options;
};

int benchBehavior(BenchArgs& args) {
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

}  // namespace

std::function<int()> addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks (human table; --json for machines)");
  bench->require_subcommand(1);
  CLI::App* behavior = bench->add_subcommand("behavior", "Event->state latency over the FMU host and the TCP link");
  behavior->add_option("--config", args->config, "Run config whose prototype.behavior is measured")->capture_default_str();
  behavior->add_flag("--json", args->json, "Print the figures as JSON");
  behavior->add_option("--events", args->options.fmuEvents, "Events timed through the FMU host")->capture_default_str();
  behavior->add_option("--round-trips", args->options.tcpEvents, "Round trips timed over the TCP link")
      ->capture_default_str();
  return [args, behavior]() { return behavior->parsed() ? benchBehavior(*args) : 2; };
}

}  // namespace imp::app
