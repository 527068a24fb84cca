#pragma once
// `imp bench video`'s options (runtime/bench/video_bench_run.hpp runs it).
#include <CLI/CLI.hpp>

#include "runtime/bench/video_bench_run.hpp"

namespace imp::app {

CLI::App* addBenchVideo(CLI::App& bench, bench::VideoBenchOptions& args);

}  // namespace imp::app
