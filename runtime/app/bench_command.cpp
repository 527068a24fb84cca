// `imp bench <what>`: benchmarks that print a human table, or figures as JSON with
// --json, and leave CSV and PNG plots in --out. Targets live here, not in tests.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "runtime/app/command.hpp"
#include "runtime/app/bench_behavior.hpp"
#include "runtime/app/bench_console.hpp"
#include "runtime/app/bench_detect.hpp"
#include "runtime/app/bench_faults.hpp"
#include "runtime/app/bench_haptics.hpp"
#include "runtime/app/bench_pipeline.hpp"
#include "runtime/app/bench_soak.hpp"
#include "runtime/app/bench_vhmr.hpp"
#include "runtime/app/bench_vision.hpp"
#include "runtime/bench/tracking_bench.hpp"
#include "runtime/core/config_files.hpp"

namespace imp::app {
namespace {

struct TrackingArgs {
  bench::TrackingBenchOptions options;
  bool json = false;
  std::string out = "out/bench";
};

int benchTracking(const TrackingArgs& args) {
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) return reportError({ErrorCode::Io, args.out + ": cannot create: " + ec.message()}, kExitFailure);
  auto result = bench::runTrackingBench(args.options, [](int done, int total) {
    std::fprintf(stderr, "\rbench tracking: position %d/%d", done, total);
    if (done == total) std::fprintf(stderr, "\n");
  });
  if (!result) return reportError(result.error(), kExitUsage);
  if (auto s = bench::writeTrackingBenchFiles(*result, args.out); !s) return reportError(s.error(), kExitFailure);
  std::cout << (args.json ? bench::trackingBenchJson(*result) : bench::trackingBenchTable(*result));
  if (!args.json)
    std::cout << "CSV and plots: " << args.out << "/tracking_bench.csv, tracking_translation.png, tracking_rotation.png\n";
  return kExitOk;
}

struct DetectArgs {
  std::string config = config::kDefaultConfig;
  int frames = 150;
  bool json = false;
  tracking::DetectorSettings detector;
};

int benchDetect(const DetectArgs& args) {
  auto config = loadConfig(args.config);
  if (!config) return reportError(config.error(), kExitUsage);
  setPace(*config, "fast");  // the bench times detection, not the camera's rate
  auto result = runDetectBench(*config, args.frames, args.detector);
  if (!result) return reportError(result.error(), exitCodeFor(result.error()));
  std::cout << (args.json ? detectBenchJson(*result) : detectBenchTable(*result));
  return kExitOk;
}

CLI::App* trackingOptions(CLI::App& bench, TrackingArgs& a) {
  CLI::App* t = bench.add_subcommand("tracking", "Dissertation 3.1.4: mono/stereo x linear/LM pose accuracy and time vs OpenCV");
  t->add_flag("--json", a.json, "Print figures as JSON");
  t->add_option("--positions", a.options.positions, "Positions on the spiral")->capture_default_str();
  t->add_option("--runs", a.options.runs, "Noise draws per position")->capture_default_str();
  t->add_option("--noise", a.options.noisePx, "Corner noise, uniform +- px")->capture_default_str();
  t->add_option("--marker-size", a.options.markerSizeM, "Marker edge in metres")->capture_default_str();
  t->add_option("--huber", a.options.huberPx, "LM Huber threshold in px (0 = least squares)")->capture_default_str();
  t->add_option("--seed", a.options.seed, "Random seed")->capture_default_str();
  t->add_option("--out", a.out, "Directory for the CSV and PNG plots")->capture_default_str();
  return t;
}

CLI::App* detectOptions(CLI::App& bench, DetectArgs& a) {
  CLI::App* d = bench.add_subcommand("detect", "Tag detection on sim frames: AprilTag full frame vs ROI vs ArUco");
  d->add_flag("--json", a.json, "Print figures as JSON");
  d->add_option("--frames", a.frames, "Stereo frames of the scenario")->capture_default_str();
  d->add_option("--decimate", a.detector.decimate, "AprilTag quad decimation")->capture_default_str();
  d->add_option("--min-white-black-diff", a.detector.minWhiteBlackDiff,
                "AprilTag: least local contrast (grey levels) thresholded")->capture_default_str();
  d->add_option("--config", a.config, "Run config whose sim camera renders the frames")->capture_default_str();
  return d;
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks (human table, or --json)");
  return commandGroup(bench, {addCommand<TrackingArgs>(*bench, trackingOptions, benchTracking),
                              addCommand<DetectArgs>(*bench, detectOptions, benchDetect),
                              addCommand<BenchVisionArgs>(*bench, addBenchVision, benchVision),
                              addCommand<BenchBehaviorArgs>(*bench, addBenchBehavior, benchBehavior),
                              addCommand<BenchPipelineArgs>(*bench, addBenchPipeline, benchPipeline),
                              addCommand<BenchSoakArgs>(*bench, addBenchSoak, benchSoak),
                              addCommand<BenchFaultsArgs>(*bench, addBenchFaults, benchFaults),
                              addCommand<BenchHapticsArgs>(*bench, addBenchHaptics, benchHaptics),
                              addCommand<BenchVhmrArgs>(*bench, addBenchVhmr, benchVhmr),
                              addCommand<BenchConsoleArgs>(*bench, addBenchConsole, benchConsole)});
}

}  // namespace imp::app
