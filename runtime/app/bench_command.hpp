#pragma once
// `imp bench behavior [--json]`: the behaviour link's latency and loss figures (behavior_bench.hpp).
#include <CLI/CLI.hpp>

#include <functional>

namespace imp::app {

std::function<int()> addBenchCommand(CLI::App& app);

}  // namespace imp::app
