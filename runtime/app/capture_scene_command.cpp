// `imp capture-scene` (dissertation §6.3.1): the options, the camera (the rig's, or a
// recording's, headless) and the GL context; the capture itself is pipeline::SceneCapture
// (runtime/pipeline/scene_capture.hpp).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#ifdef IMP_HAVE_HIGHGUI
#include <opencv2/highgui.hpp>
#endif

#include "runtime/app/bench_composition.hpp"
#include "runtime/app/command.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/pipeline/run_section.hpp"
#include "runtime/pipeline/scene_capture.hpp"
#include "sim_devices/replay_camera.hpp"

namespace imp::app {
namespace {

constexpr const char* kDefaultCaptureConfig = "embedded:sim/vhmr-capture.yaml";

struct CaptureArgs {
  std::string config = kDefaultCaptureConfig;
  std::string from, out;
  std::uint64_t frames = 0;  // 0: to the recording's end, or the config's run.frames
  pipeline::CaptureOverrides overrides;
  std::string platform = "auto";
  bool window = false;
  std::FILE* report = stdout;  // the summary at the end (a benchmark keeps its stdout for JSON)
};

// Everything the command opens, in the order it must outlive each other.
struct Opened {
  std::optional<pipeline::Rig> rig;  // the config's rig, when not replaying
  std::unique_ptr<StereoCamera> replay;
  std::unique_ptr<GpuSurface> gpu;
  StereoCamera* camera = nullptr;
  std::uint64_t frames = 0;
};

// The camera: the recording's (headless) or the config's rig's; and the frames to read.
Status openCamera(const CaptureArgs& args, const ParamNode& config, Opened& o) {
  if (!args.from.empty()) {
    auto replay = sim::ReplayCamera::open("camera", args.from, false, false, 4);
    if (!replay) return std::unexpected(replay.error());
    o.replay = std::move(*replay);
    o.camera = o.replay.get();
    o.frames = args.frames > 0 ? args.frames : std::numeric_limits<std::uint64_t>::max();
  } else {
    auto rig = buildRig(config, (std::filesystem::temp_directory_path() / "imp-capture").string());
    if (!rig) return std::unexpected(rig.error());
    o.rig.emplace(std::move(*rig));
    o.camera = o.rig->camera.get();
    // run: is read by imp run's own check, not a looser one that clamped run.frames: -5 to 1
    // (issue 30, hostile pass 4, case 2); left out, 300 frames, as a live camera never ends.
    auto run = pipeline::parseRunSection(config);
    if (!run) return std::unexpected(run.error());
    o.frames = args.frames > 0 ? args.frames : (run->frames > 0 ? run->frames : 300);
  }
  return o.camera->start();
}

// The capture's parts: the plan from the config, the camera, the GL context it draws on.
Result<std::unique_ptr<pipeline::SceneCapture>> prepare(const CaptureArgs& args, const ParamNode& config, Opened& o) {
  auto plan = pipeline::planSceneCapture(config, args.overrides);
  if (!plan) return std::unexpected(plan.error());
  if (auto s = openCamera(args, config, o); !s) return std::unexpected(s.error());
  auto gpu = createHeadlessGpu(args.platform);
  if (!gpu) return std::unexpected(gpu.error());
  o.gpu = std::move(*gpu);
  if (auto s = o.gpu->makeCurrent(); !s) return std::unexpected(s.error());
  pipeline::CaptureOutput output{args.out, args.from.empty() ? "rig of " + config.file() : "recording " + args.from,
                                 args.report, {}};
#ifdef IMP_HAVE_HIGHGUI
  if (args.window) output.showPreview = [](const cv::Mat& sheet) {
    cv::imshow("imp capture-scene", sheet);
    cv::waitKey(1);
  };
#endif
  return pipeline::SceneCapture::create(std::move(*plan), o.camera->calibration(), std::move(output));
}

int captureScene(const CaptureArgs& args) {
  auto config = loadConfig(args.config);
  if (!config) return reportError(config.error(), kExitUsage);
  setPace(*config, "fast");  // a simulated capture runs as fast as it renders
#ifndef IMP_HAVE_HIGHGUI
  if (args.window) std::fprintf(stderr, "imp capture-scene: built without OpenCV highgui: previews go to PNG only\n");
#endif
  if (args.window && std::getenv("DISPLAY") == nullptr)
    std::fprintf(stderr, "imp capture-scene: no $DISPLAY: previews go to PNG only\n");
  CaptureArgs effective = args;
  effective.window = args.window && std::getenv("DISPLAY") != nullptr;
  Opened opened;
  auto run = prepare(effective, *config, opened);
  if (!run) return reportError(run.error(), exitCodeFor(run.error()));
  if (auto s = pipeline::runSceneCapture(**run, *opened.camera, opened.frames); !s)
    return reportError(s.error(), kExitFailure);
  return kExitOk;
}

CLI::App* captureOptions(CLI::App& app, CaptureArgs& a) {
  CLI::App* c = app.add_subcommand("capture-scene", "Dissertation 6.3.1: capture the background for the IBR "
                                                    "(images + tracked poses), with previews and a coverage map");
  c->add_option("--config", a.config, "Run config: board, tracking, `ibr:` (proxy, capture) and, without --from, the rig")
      ->capture_default_str();
  c->add_option("--from", a.from, "A recording (imp run --record DIR) to capture from, headless");
  c->add_option("--out", a.out, "The dataset folder to write")->required();
  c->add_option("--frames", a.frames, "Frames to read (default: the recording's end, or the config's run.frames)");
  c->add_option("--max-images", a.overrides.maxImages, "Overrides ibr.capture.max_images");
  c->add_option("--min-move-m", a.overrides.minMoveM, "Overrides ibr.capture.min_move_m");
  c->add_option("--min-turn-deg", a.overrides.minTurnDeg, "Overrides ibr.capture.min_turn_deg");
  c->add_option("--preview-every", a.overrides.previewEvery, "Overrides ibr.capture.preview_every (0: no previews)");
  c->add_option("--eyes", a.overrides.eyes, "Overrides ibr.capture.eyes: left or both");
  c->add_option("--headless-platform", a.platform, "EGL platform: auto, surfaceless, device, default")->capture_default_str();
  c->add_flag("--window", a.window, "Also show the preview in a window (needs a display)");
  return c;
}

}  // namespace

Command addCaptureSceneCommand(CLI::App& app) { return addCommand<CaptureArgs>(app, captureOptions, captureScene); }

}  // namespace imp::app

namespace imp::app {

int captureSceneInto(const std::string& config, const std::string& out) {
  CaptureArgs a;
  a.config = config;
  a.out = out;
  a.overrides.previewEvery = 0;  // a benchmark's capture needs no previews
  a.report = stderr;   // and its stdout is the benchmark's (--json)
  return captureScene(a);
}

}  // namespace imp::app
