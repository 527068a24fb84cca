// `imp run`: opens the rig and runs the frame loop; writes frames and stats.json.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "runtime/app/command.hpp"
#include "runtime/app/contact_sheet.hpp"
#include "runtime/app/run_setup.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/pipeline/frame_loop.hpp"

namespace imp::app {
namespace {

struct RunArgs {
  std::string config = config::kDefaultConfig;
  std::uint64_t frames = 0;
  std::string out;
  std::string record;
  std::string pace;  // overrides scenario.pace when set
  bool noDegrade = false;
};

// Ctrl-C or SIGTERM: the run ends as if it reached its last frame - stats.json written,
// the video finalized, the model stopped and its unpack folder removed.
std::atomic<bool> gStopRequested{false};
extern "C" void onStopSignal(int) { gStopRequested = true; }

void stopOnSignals() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void printProgress(std::uint64_t done, std::uint64_t total) {
  if (total == 0 || (done % std::max<std::uint64_t>(1, total / 10) != 0 && done != total)) return;
  std::fprintf(stderr, "\rimp run: %llu/%llu frames (%3.0f%%)%s", static_cast<unsigned long long>(done),
               static_cast<unsigned long long>(total), 100.0 * done / total, done == total ? "\n" : "");
}

int runPipeline(const RunArgs& args) {
  auto config = loadConfig(args.config);
  if (!config) return reportError(config.error(), kExitUsage);
  if (!args.pace.empty()) setPace(*config, args.pace);
  const ParamNode* run = config->find("run");
  std::uint64_t frames = args.frames;
  std::string out = args.out;
  if (run != nullptr) {
    if (auto s = run->checkKeys({"frames", "out", "budget_hz"}); !s) return reportError(s.error(), kExitUsage);
    auto f = run->getOr<std::int64_t>("frames", 0);
    auto o = run->getOr<std::string>("out", "out");
    if (!f) return reportError(f.error(), kExitUsage);
    if (!o) return reportError(o.error(), kExitUsage);
    if (run->has("frames") && (*f < 1 || static_cast<std::uint64_t>(*f) > kMaxFrames))
      return reportError(run->at("frames").value()->error("must be within [1, " + std::to_string(kMaxFrames) +
                                                              "] (leave it out to run until the camera ends)").error(),
                         kExitUsage);
    if (frames == 0) frames = static_cast<std::uint64_t>(std::max<std::int64_t>(0, *f));
    if (out.empty()) out = *o;
  }
  if (out.empty()) out = "out";
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return reportError({ErrorCode::Io, out + ": cannot create the output directory: " + ec.message()}, kExitFailure);

  auto prepared = prepareRun(*config, out);
  if (!prepared) return reportError(prepared.error(), exitCodeFor(prepared.error()));
  PreparedRun& setup = **prepared;
  pipeline::LoopOptions& options = setup.options;
  options.limits.frames = frames;
  if (args.noDegrade) options.limits.degrade = false;
  options.stages.recordDir = args.record;
  options.hooks.progress = printProgress;
  stopOnSignals();
  options.hooks.keepGoing = [] { return !gStopRequested.load(); };
  if (frames == 0) std::cerr << "imp run: running until the camera ends or Ctrl-C\n";
  ContactSheet sheet(frames);
  options.hooks.onPresented = [&sheet](const CompositedFrame& f, std::uint64_t i, double t) { sheet.offer(f, i, t); };
  pipeline::FrameLoop loop(setup.rig, options);
  auto stats = loop.run();
  if (options.behavior) {
    options.behavior->stop();
    std::cout << "imp run: " << behaviorSummary(*options.behavior) << "\n";
  }
  if (!stats) return reportError(stats.error(), kExitFailure);
  if (gStopRequested) std::cerr << "\nimp run: stopped by a signal after " << stats->frames << " frames\n";
  const std::string statsPath = out + "/stats.json";
  if (auto s = pipeline::writeTextFile(statsPath, stats->toJson()); !s) return reportError(s.error(), kExitFailure);
  std::cout << "imp run: " << stats->summaryLine() << "; stats in " << statsPath << "\n";
  if (sheet.size() > 0) {
    const std::string sheetPath = out + "/contact_sheet.png";
    if (auto s = sheet.write(sheetPath); !s) return reportError(s.error(), kExitFailure);
    std::cout << "imp run: " << sheet.size() << " composited frames in " << sheetPath << "\n";
  }
  return kExitOk;
}

CLI::App* runOptions(CLI::App& app, RunArgs& a) {
  CLI::App* run = app.add_subcommand("run", "Run the pipeline on a rig config (default: the embedded sim rig)");
  run->add_option("--config", a.config, "Run config YAML (rig, board, prototype, scenario)")->capture_default_str();
  run->add_option("--frames", a.frames, "Stop after N frames (default: the config's run.frames)")
      ->check(CLI::Range(std::uint64_t{1}, kMaxFrames));
  run->add_option("--out", a.out, "Output directory for frames and stats.json (default: out)");
  run->add_option("--record", a.record, "Record the camera frames into DIR for the replay backend");
  run->add_option("--pace", a.pace, "Simulated rig: realtime (camera rate) or fast (as quick as the machine)")
      ->check(CLI::IsMember({"fast", "realtime"}));
  run->add_flag("--no-degrade", a.noDegrade,
                "Run every stage on every frame, late or not (tests on a loaded machine; the degrade policy "
                "otherwise skips stages that would overrun the budget)");
  return run;
}

}  // namespace

Command addRunCommand(CLI::App& app) { return addCommand<RunArgs>(app, runOptions, runPipeline); }

}  // namespace imp::app
