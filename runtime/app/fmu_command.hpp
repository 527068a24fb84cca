#pragma once
// `imp fmu info FILE` and `imp fmu run FILE ...`: inspect and run an FMU outside the pipeline.
#include <CLI/CLI.hpp>

#include <functional>

namespace imp::app {

// Adds the `fmu` subcommand to `app`; the returned function runs whichever was parsed and
// gives the exit code (0 ok, 2 bad FMU or usage, 1 the FMU failed while running).
std::function<int()> addFmuCommand(CLI::App& app);

}  // namespace imp::app
