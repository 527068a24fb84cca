#pragma once
// What every `imp` subcommand shares: exit codes, error reporting, config loading,
// and the shape a subcommand registers itself in (its CLI11 parser + its action).
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "hal/param_tree.hpp"

namespace imp::app {

inline constexpr int kExitOk = 0, kExitFailure = 1, kExitUsage = 2;

struct Command {
  CLI::App* parser = nullptr;
  std::function<int()> run;
};

// Prints "imp: <message>" on stderr and returns `code`.
int reportError(const Error& e, int code);
// 2 for config errors (bad key or value, missing file), 1 otherwise.
int exitCodeFor(const Error& e);
// A run config from disk or the embedded copy ("embedded:...").
Result<ParamNode> loadConfig(const std::string& path);
// Sets scenario.pace ("fast" or "realtime") of a run config: the simulated rig's clock.
void setPace(ParamNode& config, const std::string& pace);

Command addRunCommand(CLI::App& app);
Command addDevicesCommand(CLI::App& app);
Command addTrackCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);
Command addCalibrateCommand(CLI::App& app);
Command addDaemonCommand(CLI::App& app);
Command addFmuCommand(CLI::App& app);
Command addSimPeerCommand(CLI::App& app);
Command addBehaviorCommand(CLI::App& app);

}  // namespace imp::app
