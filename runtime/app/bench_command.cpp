// `imp bench <what>`: benchmarks that print a human table, or figures as JSON with
// --json, and leave CSV and PNG plots in --out. Targets live here, not in tests.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "runtime/app/command.hpp"
#include "runtime/app/bench_behavior.hpp"
#include "runtime/app/bench_detect.hpp"
#include "runtime/app/bench_pipeline.hpp"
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

}  // namespace

Command addBenchCommand(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks (human table, or --json)");
  bench->require_subcommand(1);
  auto tracking = std::make_shared<TrackingArgs>();
  CLI::App* t = bench->add_subcommand("tracking", "Dissertation 3.1.4: mono/stereo x linear/LM pose accuracy and time vs OpenCV");
  t->add_flag("--json", tracking->json, "Print figures as JSON");
  t->add_option("--positions", tracking->options.positions, "Positions on the spiral")->capture_default_str();
  t->add_option("--runs", tracking->options.runs, "Noise draws per position")->capture_default_str();
  t->add_option("--noise", tracking->options.noisePx, "Corner noise, uniform +- px")->capture_default_str();
  t->add_option("--marker-size", tracking->options.markerSizeM, "Marker edge in metres")->capture_default_str();
  t->add_option("--huber", tracking->options.huberPx, "LM Huber threshold in px (0 = least squares)")->capture_default_str();
  t->add_option("--seed", tracking->options.seed, "Random seed")->capture_default_str();
  t->add_option("--out", tracking->out, "Directory for the CSV and PNG plots")->capture_default_str();
  auto detect = std::make_shared<DetectArgs>();
  CLI::App* d = bench->add_subcommand("detect", "Tag detection on sim frames: AprilTag full frame vs ROI vs ArUco");
  d->add_flag("--json", detect->json, "Print figures as JSON");
  d->add_option("--frames", detect->frames, "Stereo frames of the scenario")->capture_default_str();
  d->add_option("--decimate", detect->detector.decimate, "AprilTag quad decimation")->capture_default_str();
  d->add_option("--min-white-black-diff", detect->detector.minWhiteBlackDiff,
                "AprilTag: least local contrast (grey levels) thresholded")->capture_default_str();
  d->add_option("--config", detect->config, "Run config whose sim camera renders the frames")->capture_default_str();
  auto vision = std::make_shared<BenchVisionArgs>();
  CLI::App* v = addBenchVision(*bench, *vision);
  auto behaviorArgs = std::make_shared<BenchBehaviorArgs>();
  CLI::App* b = addBenchBehavior(*bench, *behaviorArgs);
  auto pipelineArgs = std::make_shared<BenchPipelineArgs>();
  CLI::App* p = addBenchPipeline(*bench, *pipelineArgs);
  return {bench, [t, tracking, d, detect, v, vision, b, behaviorArgs, p, pipelineArgs] {
            if (p->parsed()) return benchPipeline(*pipelineArgs);
            if (b->parsed()) return benchBehavior(*behaviorArgs);
            if (t->parsed()) return benchTracking(*tracking);
            if (d->parsed()) return benchDetect(*detect);
            if (v->parsed()) return benchVision(*vision);
            return kExitUsage;
          }};
}

}  // namespace imp::app
