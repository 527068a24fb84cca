#pragma once
// `imp bench vision [--json]`: the hand pipeline's figures on the simulated rig's
// scripted presses - segmentation (table vs the naive formula vs OpenCV HSV +
// inRange), fingertip search (window vs full frame), fingertip error against
// ground truth, and whether every press gave the right button event.
#include <CLI/CLI.hpp>
#include <string>

namespace imp::app {

struct BenchVisionArgs {
  std::string config;
  std::uint64_t frames = 0;  // 0 = the config's run.frames
  bool json = false;
};

// Adds `vision` under the `bench` subcommand; `run` is set to the command to call when parsed.
CLI::App* addBenchVision(CLI::App& bench, BenchVisionArgs& args);
int benchVision(const BenchVisionArgs& args);

}  // namespace imp::app
