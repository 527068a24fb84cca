#pragma once
// A run config's `run:` section, read and checked once for every command that runs the
// loop (`imp run`, `imp daemon`): issue 30 found `run.frames: banana` refused by imp run
// and taken by the daemon, which read the section apart.
//
//   run:
//     frames: 300      # leave it out to run until the camera ends
//     out: out         # imp run's output folder (the command line's --out wins)
//     budget_hz: 30    # the frame budget the stages are timed against
#include <cstdint>
#include <optional>
#include <string>

#include "hal/param_tree.hpp"
#include "hal/result.hpp"

namespace imp::pipeline {

inline constexpr std::uint64_t kMaxRunFrames = 1'000'000'000;

struct RunSection {
  std::uint64_t frames = 0;  // 0: until the camera ends
  std::string out = "out";
  std::optional<double> budgetHz;
};

// config's `run:` (defaults when absent); errors name the file and key.
Result<RunSection> parseRunSection(const ParamNode& config);

}  // namespace imp::pipeline
