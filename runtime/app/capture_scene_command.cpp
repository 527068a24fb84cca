// `imp capture-scene` (dissertation §6.3.1): with the haptic device off the desk, the
// camera moves over the region the participant will look from; the board is tracked as
// the frame loop tracks it (tracking::DetectStage and PoseStage), and each frame that
// adds a viewpoint is stored with its tracked pose. Every `preview_every` frames the
// current view is rebuilt by IBR from the images so far, beside the camera blend field
// (Fig. 6.1), as a PNG (and in a window with --window and a display); at the end, a
// coverage map of the captured viewpoints. From the rig's camera, or headless from a
// recording (`imp run --record DIR`, then `--from DIR`). Ground truth is never read.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <tuple>
#ifdef IMP_HAVE_HIGHGUI
#include <opencv2/highgui.hpp>
#endif

#include "runtime/app/bench_composition.hpp"
#include "runtime/app/command.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/ibr/capture_selector.hpp"
#include "runtime/ibr/coverage_map.hpp"
#include "runtime/ibr/ibr_config.hpp"
#include "runtime/ibr/ibr_figures.hpp"
#include "runtime/ibr/ibr_renderer.hpp"
#include "runtime/ibr/scene_dataset.hpp"
#include "runtime/tracking/frame_tracker.hpp"
#include "sim_devices/replay_camera.hpp"

namespace imp::app {
namespace {

using tracking::TrackingResult;

constexpr const char* kDefaultCaptureConfig = "embedded:sim/vhmr-capture.yaml";

struct CaptureArgs {
  std::string config = kDefaultCaptureConfig;
  std::string from, out;
  std::uint64_t frames = 0;  // 0: to the recording's end, or the config's run.frames
  std::optional<int> maxImages, previewEvery;  // unset: the config's
  std::optional<double> minMoveM, minTurnDeg;
  std::string eyes, platform = "auto";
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

struct Tallies {
  std::uint64_t frames = 0, tracked = 0;
  double lastPreviewPsnr = 0, lastPreviewMs = 0;
};

class CaptureRun {
 public:
  CaptureRun(const CaptureArgs& args, const product::Board& board, const tracking::TrackingConfig& tracking,
             tracking::DetectStage detect, ibr::IbrConfig ibrConfig, ibr::DatasetWriter writer,
             std::unique_ptr<ibr::IbrRenderer> renderer, const StereoCalibration& calibration)
      : args_(args), tracker_(std::move(detect), board, calibration, tracking), ibr_(std::move(ibrConfig)),
        selector_(ibr_.capture), writer_(std::move(writer)), renderer_(std::move(renderer)), calibration_(calibration) {}

  Status frame(const StereoFrame& f);
  Status finish(double seconds);

 private:
  Status keep(const StereoFrame& f, const Eigen::Isometry3d& T_camL_board, const TrackingResult& r);
  Status preview(const StereoFrame& f, const Eigen::Isometry3d& T_camL_board);

  const CaptureArgs& args_;
  tracking::FrameTracker tracker_;
  ibr::IbrConfig ibr_;
  ibr::CaptureSelector selector_;
  ibr::DatasetWriter writer_;
  std::unique_ptr<ibr::IbrRenderer> renderer_;
  StereoCalibration calibration_;
  Tallies tallies_;
  cv::Mat lastPreview_;
};

Status CaptureRun::keep(const StereoFrame& f, const Eigen::Isometry3d& T_camL_board, const TrackingResult& r) {
  for (int eye = 0; eye < (ibr_.capture.bothEyes ? 2 : 1); ++eye) {
    const ImageView& image = eye == 0 ? f.left : f.right;
    const Eigen::Isometry3d T_cam_board = eye == 0 ? T_camL_board : calibration_.T_camR_camL() * T_camL_board;
    if (image.data == nullptr || !selector_.addsViewpoint(T_cam_board)) continue;
    ibr::CapturedView view;
    view.eye = eye;
    view.timestamp = eye == 0 ? f.timestampLeft : f.timestampRight;
    view.tracking = tracking::toString(r.mode);
    view.rmsPx = r.rmsPx;
    view.T_cam_board = T_cam_board;
    if (auto s = writer_.add(view, image); !s) return s;
    if (auto s = renderer_->addSource(image, eye, T_cam_board); !s) return s;
    selector_.keep(T_cam_board);
  }
  return {};
}

// Fig. 6.1: the current view rebuilt from the images so far, and its blend field.
Status CaptureRun::preview(const StereoFrame& f, const Eigen::Isometry3d& T_camL_board) {
  if (renderer_->sourceCount() == 0 || f.left.data == nullptr) return {};
  const TimestampNs t0 = monotonicNowNs();
  ibr::IbrView view;
  view.T_cam_board = T_camL_board;
  auto rebuilt = renderer_->render(view);
  if (!rebuilt) return std::unexpected(rebuilt.error());
  tallies_.lastPreviewMs = nsToSeconds(monotonicNowNs() - t0) * 1e3;
  view.output = ibr::IbrOutput::BlendField;
  auto blend = renderer_->render(view);
  if (!blend) return std::unexpected(blend.error());
  const cv::Mat live = toMat(f.left).clone();
  tallies_.lastPreviewPsnr = ibr::psnr(live, ibr::rgbaToBgr(*rebuilt), ibr::fullCoverage(*rebuilt));
  char caption[160];
  std::snprintf(caption, sizeof caption, "frame %llu: %zu captured images; IBR vs live %.1f dB where covered",
                static_cast<unsigned long long>(tallies_.frames), renderer_->sourceCount(), tallies_.lastPreviewPsnr);
  lastPreview_ = ibr::previewSheet(live, *rebuilt, *blend, caption);
  char name[64];
  std::snprintf(name, sizeof name, "/preview/frame_%06llu.png", static_cast<unsigned long long>(tallies_.frames));
  if (!cv::imwrite(writer_.dir() + name, lastPreview_)) return fail(ErrorCode::Io, writer_.dir() + name + ": cannot write");
#ifdef IMP_HAVE_HIGHGUI
  if (args_.window) {
    cv::imshow("imp capture-scene", lastPreview_);
    cv::waitKey(1);
  }
#endif
  return {};
}

Status CaptureRun::frame(const StereoFrame& f) {
  const TrackingResult* r = tracker_.process(f).result;  // as the frame loop tracks the board
  const bool good = r != nullptr && !r->lost && r->rmsPx <= ibr_.capture.maxRmsPx;
  tallies_.tracked += good;
  if (good)
    if (auto s = keep(f, r->T_camL_board, *r); !s) return s;
  const int every = ibr_.capture.previewEvery;
  if (good && every > 0 && tallies_.frames % static_cast<std::uint64_t>(every) == 0)
    if (auto s = preview(f, r->T_camL_board); !s) return s;
  ++tallies_.frames;
  std::fprintf(stderr, "\rimp capture-scene: frame %llu, %zu images kept, tracking %s%s",
               static_cast<unsigned long long>(tallies_.frames), selector_.count(),
               r != nullptr ? tracking::toString(r->mode) : "none", selector_.full() ? " (full)      " : "        ");
  return {};
}

Status CaptureRun::finish(double seconds) {
  std::fprintf(stderr, "\n");
  if (auto s = writer_.finish(); !s) return s;
  const ibr::Coverage coverage = ibr::coverageMap(renderer_->sources(), renderer_->geometry().mesh());
  const std::string dir = writer_.dir();
  if (!cv::imwrite(dir + "/coverage.png", coverage.image)) return fail(ErrorCode::Io, dir + "/coverage.png: cannot write");
  if (!lastPreview_.empty() && !cv::imwrite(dir + "/preview.png", lastPreview_))
    return fail(ErrorCode::Io, dir + "/preview.png: cannot write");
  const std::size_t vertices = renderer_->geometry().mesh().vertices.size();
  std::FILE* out = args_.report;
  std::fprintf(out, "imp capture-scene: %zu images kept from %llu frames (%llu tracked) in %.1f s (%.1f ms/frame)\n",
               writer_.count(), static_cast<unsigned long long>(tallies_.frames),
               static_cast<unsigned long long>(tallies_.tracked), seconds,
               tallies_.frames > 0 ? seconds * 1e3 / static_cast<double>(tallies_.frames) : 0.0);
  std::fprintf(out, "  proxy vertices seen: %zu of %zu (%.0f%%)", coverage.seenVertices, vertices,
               vertices > 0 ? 100.0 * coverage.seenVertices / vertices : 0.0);
  if (!lastPreview_.empty())
    std::fprintf(out, "; last preview: IBR vs live %.1f dB, rendered in %.1f ms", tallies_.lastPreviewPsnr,
                 tallies_.lastPreviewMs);
  std::fprintf(out, "\n  dataset %s (manifest.yaml, poses.csv, images/), coverage.png%s\n", dir.c_str(),
               lastPreview_.empty() ? "" : ", preview.png, preview/");
  return {};
}

Status applyOverrides(const CaptureArgs& a, ibr::CaptureSettings& c) {
  using ibr::CaptureKey;
  const std::tuple<const char*, CaptureKey, std::optional<double>> given[] = {
      {"--max-images", CaptureKey::MaxImages, a.maxImages},
      {"--preview-every", CaptureKey::PreviewEvery, a.previewEvery},
      {"--min-move-m", CaptureKey::MinMoveM, a.minMoveM},
      {"--min-turn-deg", CaptureKey::MinTurnDeg, a.minTurnDeg}};
  for (const auto& [option, key, value] : given)
    if (const std::string problem = value ? ibr::captureRangeProblem(key, *value) : ""; !problem.empty())
      return fail(ErrorCode::InvalidArgument, std::string(option) + ": " + problem);
  if (a.maxImages) c.maxImages = *a.maxImages;
  if (a.previewEvery) c.previewEvery = *a.previewEvery;
  if (a.minMoveM) c.minMoveM = *a.minMoveM;
  if (a.minTurnDeg) c.minTurnDeg = *a.minTurnDeg;
  if (!a.eyes.empty() && a.eyes != "left" && a.eyes != "both")
    return fail(ErrorCode::InvalidArgument, "--eyes: expected left or both, got '" + a.eyes + "'");
  if (!a.eyes.empty()) c.bothEyes = a.eyes == "both";
  return {};
}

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
    const ParamNode* run = config.find("run");
    auto frames = run != nullptr ? run->getOr<std::int64_t>("frames", 300) : Result<std::int64_t>(300);
    if (!frames) return std::unexpected(frames.error());
    o.frames = args.frames > 0 ? args.frames : static_cast<std::uint64_t>(std::max<std::int64_t>(1, *frames));
  }
  return o.camera->start();
}

// The run's parts from the config: board, tracking, the `ibr:` section, GL, dataset.
Result<std::unique_ptr<CaptureRun>> prepare(const CaptureArgs& args, const ParamNode& config, Opened& o) {
  auto product = product::ProductModel::parse(config);
  if (!product) return std::unexpected(product.error());
  if (!product->board) return config.error("capture-scene tracks the board: the config needs `board:` (or a prototype with tags)");
  tracking::TrackingConfig trackingConfig;
  if (const ParamNode* node = config.find("tracking")) {
    auto parsed = tracking::parseTrackingConfig(*node);
    if (!parsed) return std::unexpected(parsed.error());
    trackingConfig = *parsed;
  }
  auto ibrNode = config.at("ibr");
  if (!ibrNode) return std::unexpected(ibrNode.error());
  auto ibrConfig = ibr::parseIbrConfig(**ibrNode);
  if (!ibrConfig) return std::unexpected(ibrConfig.error());
  if (auto s = applyOverrides(args, ibrConfig->capture); !s) return std::unexpected(s.error());
  if (auto s = openCamera(args, config, o); !s) return std::unexpected(s.error());
  auto detect = tracking::DetectStage::create(trackingConfig);
  if (!detect) return std::unexpected(detect.error());
  auto gpu = createHeadlessGpu(args.platform);
  if (!gpu) return std::unexpected(gpu.error());
  o.gpu = std::move(*gpu);
  if (auto s = o.gpu->makeCurrent(); !s) return std::unexpected(s.error());
  const StereoCalibration& calibration = o.camera->calibration();
  auto renderer = ibr::IbrRenderer::create(calibration, ibrConfig->proxy, ibrConfig->capture.maxImages);
  if (!renderer) return std::unexpected(renderer.error());
  auto writer = ibr::DatasetWriter::create(args.out, calibration, ibrConfig->proxy,
                                           args.from.empty() ? "rig of " + config.file() : "recording " + args.from);
  if (!writer) return std::unexpected(writer.error());
  std::error_code ec;
  std::filesystem::create_directories(args.out + "/preview", ec);
  return std::make_unique<CaptureRun>(args, *product->board, trackingConfig, std::move(*detect), std::move(*ibrConfig),
                                      std::move(*writer), std::move(*renderer), calibration);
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
  const TimestampNs t0 = monotonicNowNs();
  for (std::uint64_t i = 0; i < opened.frames; ++i) {
    auto lease = opened.camera->acquire(1'000'000'000);
    if (!lease && lease.error().code == ErrorCode::NotFound) break;  // the recording's end
    if (!lease) return reportError(lease.error(), kExitFailure);
    if (auto s = (*run)->frame(**lease); !s) return reportError(s.error(), kExitFailure);
  }
  if (auto s = (*run)->finish(nsToSeconds(monotonicNowNs() - t0)); !s) return reportError(s.error(), kExitFailure);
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
  c->add_option("--max-images", a.maxImages, "Overrides ibr.capture.max_images");
  c->add_option("--min-move-m", a.minMoveM, "Overrides ibr.capture.min_move_m");
  c->add_option("--min-turn-deg", a.minTurnDeg, "Overrides ibr.capture.min_turn_deg");
  c->add_option("--preview-every", a.previewEvery, "Overrides ibr.capture.preview_every (0: no previews)");
  c->add_option("--eyes", a.eyes, "Overrides ibr.capture.eyes: left or both");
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
  a.previewEvery = 0;  // a benchmark's capture needs no previews
  a.report = stderr;   // and its stdout is the benchmark's (--json)
  return captureScene(a);
}

}  // namespace imp::app
