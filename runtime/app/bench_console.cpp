#include "runtime/app/bench_console.hpp"

namespace imp::app {

CLI::App* addBenchConsole(CLI::App& bench, bench::ConsoleBenchRun& a) {
  CLI::App* c = bench.add_subcommand("console", "Web console observers (live view + events) vs none: the frame loop's cost");
  c->add_flag("--json", a.json, "Print figures as JSON");
  c->add_option("--config", a.config, "Run config with a session.study (default: the oven study, 30 Hz sim rig)");
  c->add_option("--observers", a.observers, "Observers in the second phase")->check(CLI::Range(1, 20))->capture_default_str();
  c->add_option("--seconds", a.seconds, "Length of each phase")->check(CLI::Range(2.0, 3600.0))->capture_default_str();
  c->add_option("--watch-seconds", a.watchSeconds,
                 "Length of the observed phase (default: --seconds); 3600 answers the RSS target of an hour")
      ->check(CLI::Range(2.0, 7200.0));
  c->add_option("--out", a.out, "Folder for the daemon's files")->capture_default_str();
  return c;
}

}  // namespace imp::app
