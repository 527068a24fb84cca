// `imp bench <what>`: benchmarks that print a human table, or figures as JSON with
// --json, and leave CSV and PNG plots in --out. Targets live here, not in tests.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "runtime/app/bench_composition.hpp"
#include "runtime/app/command.hpp"
#include "runtime/app/run_setup.hpp"
#include "runtime/behavior/behavior_bench.hpp"
#include "runtime/bench/detect_bench.hpp"
#include "runtime/bench/haptics_bench.hpp"
#include "runtime/bench/pipeline_bench.hpp"
#include "runtime/bench/soak_bench.hpp"
#include "runtime/app/bench_video.hpp"
#include "runtime/app/bench_console.hpp"
#include "runtime/bench/tracking_bench.hpp"
#include "runtime/bench/vhmr_bench.hpp"
#include "runtime/bench/vision_bench.hpp"
#include "runtime/faults/fault_matrix.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/behavior/create_behavior.hpp"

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

// A bench's Status as the exit code: 0, or the error on stderr and 2 for a config error, else 1.
int exitFor(const Status& s) { return s ? kExitOk : reportError(s.error(), exitCodeFor(s.error())); }

// The bench with the composition's parts: the rig, the sim camera, the prepared loop...
template <class Options, Status (*Run)(const Options&, const bench::Composition&)>
int runWithParts(const Options& options) {
  return exitFor(Run(options, benchComposition()));
}

struct BehaviorArgs {
  std::string config = config::kDefaultConfig;
  bool json = false;
  behavior::BehaviorBenchOptions options;
};

int benchBehavior(BehaviorArgs& args) {
  auto bc = behavior::loadPrototypeBehavior(args.config);
  if (!bc) {
    std::cerr << "imp bench behavior: " << bc.error().message << "\n";
    return 2;
  }
  args.options.progress = [](const std::string& s) { std::fprintf(stderr, "imp bench behavior: %s\n", s.c_str()); };
  auto result = behavior::runBehaviorBench(*bc, args.options);
  if (!result) {
    std::cerr << "imp bench behavior: " << result.error().message << "\n";
    return 1;
  }
  std::cout << (args.json ? result->toJson() : result->table());
  return 0;
}

CLI::App* trackingOptions(CLI::App& bench, TrackingArgs& a) {
  CLI::App* t = bench.add_subcommand("tracking", "Dissertation 3.1.4: mono/stereo x linear/LM pose accuracy and time vs OpenCV");
  t->add_flag("--json", a.json, "Print figures as JSON");
  t->add_option("--positions", a.options.positions, "Positions on the spiral")->capture_default_str()->check(CLI::Range(1, 100'000));
  t->add_option("--runs", a.options.runs, "Noise draws per position")->capture_default_str()->check(CLI::Range(1, 10'000));
  t->add_option("--noise", a.options.noisePx, "Corner noise, uniform +- px")->capture_default_str()->check(finiteWithin(0, 100));
  t->add_option("--marker-size", a.options.markerSizeM, "Marker edge in metres")->capture_default_str()->check(finiteWithin(0.005, 2));
  t->add_option("--huber", a.options.huberPx, "LM Huber threshold in px (0 = least squares)")->capture_default_str()
      ->check(finiteWithin(0, 100));
  t->add_option("--seed", a.options.seed, "Random seed")->capture_default_str();
  t->add_option("--out", a.out, "Directory for the CSV and PNG plots")->capture_default_str();
  return t;
}

CLI::App* detectOptions(CLI::App& bench, bench::DetectBenchOptions& a) {
  CLI::App* d = bench.add_subcommand("detect", "Tag detection on sim frames: AprilTag full frame vs ROI vs ArUco");
  d->add_flag("--json", a.json, "Print figures as JSON");
  d->add_option("--frames", a.frames, "Stereo frames of the scenario")->capture_default_str()->check(CLI::Range(1, 1'000'000));
  d->add_option("--decimate", a.detector.decimate, "AprilTag quad decimation")->capture_default_str()->check(finiteWithin(1, 8));
  d->add_option("--min-white-black-diff", a.detector.minWhiteBlackDiff,
                "AprilTag: least local contrast (grey levels) thresholded")->capture_default_str()
      ->check(CLI::Range(0, 255));
  d->add_option("--config", a.config, "Run config whose sim camera renders the frames")->capture_default_str();
  return d;
}

CLI::App* visionOptions(CLI::App& bench, bench::VisionBenchOptions& a) {
  CLI::App* cmd = bench.add_subcommand("vision", "Segmentation, fingertip and press figures on the simulated rig");
  cmd->add_option("--config", a.config, "Run config YAML with a sim camera, `vision` and `prototype`")
      ->capture_default_str();
  cmd->add_option("--frames", a.frames, "Frames of the scenario (default: the config's run.frames)");
  cmd->add_flag("--json", a.json, "Print machine-readable figures");
  return cmd;
}

CLI::App* behaviorOptions(CLI::App& bench, BehaviorArgs& a) {
  CLI::App* behavior = bench.add_subcommand("behavior", "Event->state latency over the FMU host and the TCP link");
  behavior->add_option("--config", a.config, "Run config whose prototype.behavior is measured")->capture_default_str();
  behavior->add_flag("--json", a.json, "Print the figures as JSON");
  behavior->add_option("--events", a.options.fmuEvents, "Events timed through the FMU host")->capture_default_str()
      ->check(CLI::Range(1, 1'000'000));
  behavior->add_option("--round-trips", a.options.tcpEvents, "Round trips timed over the TCP link")->capture_default_str()
      ->check(CLI::Range(1, 1'000'000));
  return behavior;
}

CLI::App* pipelineOptions(CLI::App& bench, bench::PipelineBenchOptions& a) {
  CLI::App* p = bench.add_subcommand("pipeline", "The frame loop on the sim rig: CPU stages vs budget, rendering, latency");
  p->add_option("--config", a.config, "Run config (its display is replaced by the null one)")->capture_default_str();
  p->add_option("--frames", a.frames, "Stereo frames")->capture_default_str()->check(CLI::Range(std::uint64_t{1}, kMaxFrames));
  p->add_option("--budget-hz", a.budgetHz, "Frame budget as a rate (default: the camera's)")
      ->check(finiteWithin(1, 1000));
  p->add_flag("--json", a.json, "Print the stats as JSON");
  p->add_flag("!--no-render", a.render, "No picture at all: the CPU stages alone");
  p->add_option("--out", a.out, "Directory for the plot and the JSON")->capture_default_str();
  return p;
}

CLI::App* soakOptions(CLI::App& bench, bench::SoakBenchOptions& a) {
  CLI::App* s = bench.add_subcommand("soak", "A long run in the daemon's configuration: what grows (memory, fds, threads)");
  s->add_option("--frames", a.frames, "Frames to run")->capture_default_str()->check(CLI::Range(std::uint64_t{1}, kMaxFrames));
  s->add_option("--warmup", a.warmupFrames, "Frames before the baseline is taken")->capture_default_str()
      ->check(CLI::Range(std::uint64_t{0}, kMaxFrames));
  s->add_option("--config", a.config, "Run config")->capture_default_str();
  s->add_flag("--render", a.render, "Composite every frame (llvmpipe: slow)");
  s->add_flag("--session", a.session,
              "Run a daemon session beside the loop: the session desk, its control socket and a client asking "
              "the status every 100 ms");
  s->add_flag("--json", a.json, "Print the figures as JSON");
  return s;
}

CLI::App* faultsOptions(CLI::App& bench, faults::FaultMatrixOptions& a) {
  CLI::App* f = bench.add_subcommand("faults", "The fault matrix: faults injected on the sim rig, recovery and events lost");
  f->add_option("--config", a.config, "Run config (the sim rig)")->capture_default_str();
  f->add_option("--only", a.only, "Only the faults whose name contains this");
  f->add_flag("--json", a.json, "Print the figures as JSON");
  return f;
}

// 1 when a fault that ran was not recovered.
int benchFaults(const faults::FaultMatrixOptions& options) {
  auto recovered = faults::runFaultMatrix(options, faultParts());
  if (!recovered) return reportError(recovered.error(), kExitUsage);
  return *recovered ? kExitOk : kExitFailure;
}

CLI::App* hapticsOptions(CLI::App& bench, bench::HapticsBenchOptions& a) {
  CLI::App* h = bench.add_subcommand("haptics", "The haptic loop on the sim arm in real time beside the frame loop");
  h->add_option("--config", a.config, "Run config with a `haptics:` section")->capture_default_str();
  h->add_option("--duration", a.durationS, "Seconds of the randomized run")->capture_default_str()->check(finiteWithin(1, 3600));
  h->add_option("--stalls", a.stalls, "Stalls injected in the second run (servo and physics alternately)")
      ->capture_default_str()->check(CLI::Range(0, 64));
  h->add_option("--seed", a.seed, "Seed of the random hand targets")->capture_default_str();
  h->add_option("--repeats", a.repeats, "Randomized runs (the same hand): the spread of their figures")
      ->capture_default_str()->check(CLI::Range(1, 20));
  h->add_flag("--json", a.json, "Print the figures as JSON");
  h->add_option("--out", a.out, "Directory for the servo period histogram (PNG)")->capture_default_str();
  return h;
}

CLI::App* vhmrOptions(CLI::App& bench, bench::VhmrBenchOptions& a) {
  CLI::App* c = bench.add_subcommand("vhmr", "Issue 14: the haptic device erased by IBR on the sim desk - camouflage "
                                              "PSNR, visible device pixels, hand misalignment, IBR and CPU cost");
  c->add_option("--config", a.config, "Run config of the desk (rig, board, scenario, ibr, vhmr)")->capture_default_str();
  c->add_option("--capture-config", a.captureConfig, "Capture config when no --dataset is given")->capture_default_str();
  c->add_option("--dataset", a.dataset, "A capture-scene dataset (default: OUT/scene, captured when missing)");
  c->add_option("--out", a.out, "Folder for the PNGs (and the dataset)")->capture_default_str();
  c->add_option("--frames", a.frames, "Frames to composite and score")->check(CLI::Range(1, 100000))->capture_default_str();
  c->add_option("--warmup", a.warmup, "Tracked frames scored but not timed (caches, first allocations)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  c->add_flag("--json", a.json, "Print figures as JSON");
  return c;
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
  CLI::App* group = app.add_subcommand("bench", "Benchmarks (human table, or --json)");
  using namespace bench;
  return commandGroup(
      group, {addCommand<TrackingArgs>(*group, trackingOptions, benchTracking),
              addCommand<DetectBenchOptions>(*group, detectOptions, runWithParts<DetectBenchOptions, runDetectBench>),
              addCommand<VisionBenchOptions>(*group, visionOptions, runWithParts<VisionBenchOptions, runVisionBench>),
              addCommand<BehaviorArgs>(*group, behaviorOptions, benchBehavior),
              addCommand<PipelineBenchOptions>(*group, pipelineOptions, runWithParts<PipelineBenchOptions, runPipelineBench>),
              addCommand<SoakBenchOptions>(*group, soakOptions, runWithParts<SoakBenchOptions, runSoakBench>),
              addCommand<faults::FaultMatrixOptions>(*group, faultsOptions, benchFaults),
              addCommand<HapticsBenchOptions>(*group, hapticsOptions, runWithParts<HapticsBenchOptions, runHapticsBench>),
              addCommand<VhmrBenchOptions>(*group, vhmrOptions, runWithParts<VhmrBenchOptions, runVhmrBench>),
              addCommand<VideoBenchOptions>(*group, addBenchVideo, runWithParts<VideoBenchOptions, runVideoBench>),
              addCommand<ConsoleBenchRun>(*group, addBenchConsole, [](const ConsoleBenchRun& o) { return exitFor(runConsoleBench(o)); })});
}

}  // namespace imp::app
