#pragma once
// `imp bench console`'s options (runtime/bench/console_bench_run.hpp runs it).
#include <CLI/CLI.hpp>

#include "runtime/bench/console_bench_run.hpp"

namespace imp::app {

CLI::App* addBenchConsole(CLI::App& bench, bench::ConsoleBenchRun& args);

}  // namespace imp::app
