#pragma once
// What every `imp` subcommand shares: exit codes, error reporting, config loading,
// and the shape a subcommand registers itself in (its CLI11 parser + its action).
#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"
#include "runtime/pipeline/run_section.hpp"

namespace imp::app {

inline constexpr int kExitOk = 0, kExitFailure = 1, kExitUsage = 2;

// The most frames a run may ask for (about 4 months at 90 Hz): beyond is a typo.
inline constexpr std::uint64_t kMaxFrames = pipeline::kMaxRunFrames;

// A number option within [lo, hi] and finite (CLI::Range lets NaN through).
CLI::Validator finiteWithin(double lo, double hi);

struct Command {
  CLI::App* parser = nullptr;
  std::function<int()> run;
};

// One subcommand over an `Args` that its parser fills and its action reads: both hold
// it, so it outlives the parse. `declare(parent, args)` adds the subcommand with its
// options and returns it; `action(args)` runs it.
template <class Args, class Declare, class Action>
Command addCommand(CLI::App& parent, Declare declare, Action action) {
  auto args = std::make_shared<Args>();
  CLI::App* parser = declare(parent, *args);
  return {parser, [args, action] { return action(*args); }};
}

// A subcommand of subcommands (`imp bench tracking`, `imp calibrate camera`): one of
// `children` must be given, and that one runs.
Command commandGroup(CLI::App* group, std::vector<Command> children);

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
Command addCaptureSceneCommand(CLI::App& app);
Command addRecoverCommand(CLI::App& app);
Command addReplayCommand(CLI::App& app);
Command addStudyCommand(CLI::App& app);
Command addCtlCommand(CLI::App& app);

}  // namespace imp::app
