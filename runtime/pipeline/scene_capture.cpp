#include "runtime/pipeline/scene_capture.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <tuple>

#include "runtime/core/image_mat.hpp"
#include "runtime/core/image_write.hpp"
#include "runtime/core/out_path.hpp"
#include "runtime/core/product/product_model.hpp"
#include "runtime/ibr/coverage_map.hpp"
#include "runtime/ibr/ibr_figures.hpp"
#include "runtime/pipeline/frame_source.hpp"

namespace imp::pipeline {
namespace {

Status applyOverrides(const CaptureOverrides& a, ibr::CaptureSettings& c) {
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

}  // namespace

Result<ScenePlan> planSceneCapture(const ParamNode& config, const CaptureOverrides& overrides) {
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
  if (auto s = applyOverrides(overrides, ibrConfig->capture); !s) return std::unexpected(s.error());
  return ScenePlan{std::move(*product->board), trackingConfig, std::move(*ibrConfig)};
}

Result<std::unique_ptr<SceneCapture>> SceneCapture::create(ScenePlan plan, const StereoCalibration& calibration,
                                                           CaptureOutput output) {
  auto detect = tracking::DetectStage::create(plan.tracking);
  if (!detect) return std::unexpected(detect.error());
  auto renderer = ibr::IbrRenderer::create(calibration, plan.ibr.proxy, plan.ibr.capture.maxImages);
  if (!renderer) return std::unexpected(renderer.error());
  // preview/ first, so that a link planted there (issue 30, hostile pass 3, case 19) is
  // refused before anything is written.
  std::error_code ec;
  std::filesystem::create_directories(output.dir + "/preview", ec);
  if (ec) return fail(ErrorCode::Io, output.dir + "/preview: cannot create: " + ec.message());
  if (auto s = files::checkResolvesUnder(output.dir, output.dir + "/preview", "scene capture preview/"); !s)
    return std::unexpected(s.error());
  auto writer = ibr::DatasetWriter::create(output.dir, calibration, plan.ibr.proxy, output.source);
  if (!writer) return std::unexpected(writer.error());
  return std::unique_ptr<SceneCapture>(new SceneCapture(std::move(plan), std::move(*detect), std::move(*writer),
                                                        std::move(*renderer), calibration, std::move(output)));
}

SceneCapture::SceneCapture(ScenePlan plan, tracking::DetectStage detect, ibr::DatasetWriter writer,
                           std::unique_ptr<ibr::IbrRenderer> renderer, const StereoCalibration& calibration,
                           CaptureOutput output)
    : output_(std::move(output)), tracker_(std::move(detect), plan.board, calibration, plan.tracking),
      ibr_(std::move(plan.ibr)), selector_(ibr_.capture), writer_(std::move(writer)), renderer_(std::move(renderer)),
      calibration_(calibration) {}

Status SceneCapture::keep(const StereoFrame& f, const Eigen::Isometry3d& T_camL_board, const tracking::TrackingResult& r) {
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
Status SceneCapture::preview(const StereoFrame& f, const Eigen::Isometry3d& T_camL_board) {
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
  if (auto s = files::writeImage(writer_.dir() + name, lastPreview_, files::Sync::No); !s) return s;
  if (output_.showPreview) output_.showPreview(lastPreview_);
  return {};
}

Status SceneCapture::frame(const StereoFrame& f) {
  const tracking::TrackingResult* r = tracker_.process(f).result;  // as the frame loop tracks the board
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

Status SceneCapture::finish(double seconds) {
  std::fprintf(stderr, "\n");
  if (auto s = writer_.finish(); !s) return s;
  const ibr::Coverage coverage = ibr::coverageMap(renderer_->sources(), renderer_->geometry().mesh());
  const std::string dir = writer_.dir();
  if (auto s = files::writeImage(dir + "/coverage.png", coverage.image); !s) return s;
  if (!lastPreview_.empty())
    if (auto s = files::writeImage(dir + "/preview.png", lastPreview_); !s) return s;
  const std::size_t vertices = renderer_->geometry().mesh().vertices.size();
  std::FILE* out = output_.report;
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

Status runSceneCapture(SceneCapture& capture, StereoCamera& camera, std::uint64_t frames) {
  const TimestampNs t0 = monotonicNowNs();
  FrameSourceOptions options;
  options.frames = frames;  // a recording's end ends the capture early
  auto pulled = pullFrames(camera, options, [&](std::uint64_t, const StereoFrame& f) -> Result<FrameAction> {
    if (auto s = capture.frame(f); !s) return std::unexpected(s.error());
    return FrameAction::Next;
  });
  if (!pulled) return std::unexpected(pulled.error());
  return capture.finish(nsToSeconds(monotonicNowNs() - t0));
}

}  // namespace imp::pipeline
