#include "runtime/bench/vhmr_bench.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hal/ground_truth.hpp"
#include "runtime/bench/hand_alignment.hpp"
#include "runtime/pipeline/frame_source.hpp"
#include "runtime/pipeline/haptic_setup.hpp"
#include "runtime/pipeline/haptic_to_vhmr.hpp"
#include "runtime/core/run_config.hpp"
#include "runtime/core/eye_pair.hpp"
#include "runtime/core/image_write.hpp"
#include "runtime/core/lens_model.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/sample_series.hpp"
#include "runtime/ibr/ibr_figures.hpp"
#include "runtime/vhmr/hand_shift.hpp"
#include "runtime/ibr/scene_dataset.hpp"
#include "runtime/render/compositor.hpp"
#include "runtime/tracking/frame_tracker.hpp"
#include "runtime/vhmr/eye_masks.hpp"
#include "runtime/vhmr/vhmr_settings.hpp"
#include "runtime/vision/hsi_segmenter.hpp"

namespace imp::bench {
namespace {

using json::Json;
using json::fixed;
using json::formatJson;

// A pixel whose raw and true-background colours differ by less than this (sum of the
// channels' absolute differences) shows nothing of the device either way: it is not
// counted as a visible device pixel (the sim's noise is 2 grey levels per channel).
constexpr int kVisibleDiff = 24;

struct VhmrFigures {
  double sqErr = 0, sqErrRaw = 0;  // over the scored device pixels: the composite, and plain video
  std::size_t scored = 0, deviceDiffering = 0, deviceVisible = 0, truthDevice = 0, trackedFrames = 0;
  std::size_t baselineDiffers = 0;  // poses or masks of the one-core run unlike the two-core run's
  double rightEyeOnWorkerPct = 0;   // frames whose right eye's segmentation and masks ran on the second core
  double sqErrVacated = 0;  // where the camera saw the hand and nothing is drawn now: the IBR's refill
  std::size_t vacated = 0, handAligned = 0;
  SampleSeries misalignBefore, misalignAfter, ibrMs, plainMs, ibrOwnMs, cpuMs, cpuOneCoreMs, trackMs, segmentMs, masksMs;
  std::size_t ibrTriangles = 0, proxyVertices = 0, images = 0, handPixels = 0;
  SampleSeries separationMm;  // |S| per scored frame
  bool separationFromHaptics = false;
};

struct Opened {
  std::optional<pipeline::Rig> rig;
  std::unique_ptr<ibr::IbrRenderer> ibr;
  std::unique_ptr<render::Compositor> compositor;
  std::optional<tracking::FrameTracker> tracker;
  std::optional<tracking::FrameTracker> oneCoreTracker;  // the same, its eyes in turn: the baseline
  std::optional<vision::HsiSegmenter> segmenter;
  std::optional<vhmr::EyeMasker> masker;
  product::Prototype noProduct;
  tracking::TrackingConfig trackingConfig;
  // The config's haptic loop (`haptics:`): S from its physics. None: S = 0.
  std::shared_ptr<haptics::HapticLoop> haptics;
};

double msSince(TimestampNs t0) { return nsToSeconds(monotonicNowNs() - t0) * 1e3; }

// The dataset: --dataset, or OUT/scene, captured there first when it holds none.
Result<ibr::SceneDataset> dataset(const VhmrBenchOptions& args, const Composition& c) {
  std::string dir = args.dataset;
  if (dir.empty()) {
    dir = args.out + "/scene";
    if (!std::filesystem::exists(dir + "/manifest.yaml")) {
      std::fprintf(stderr, "imp bench vhmr: capturing the background into %s\n", dir.c_str());
      if (auto s = c.captureScene(args.captureConfig, dir); !s)
        return fail(ErrorCode::Io, "the scene capture into " + dir + " failed (" + s.error().message + ")");
    }
  }
  return ibr::SceneDataset::load(dir);
}

Status openMaskers(const ParamNode& config, Opened& o) {
  auto node = config.at("vhmr");
  if (!node) return std::unexpected(node.error());
  if (!o.rig->haptic) return config.error("bench vhmr needs the rig's haptic device (rig.devices.haptic)");
  auto settings = vhmr::parseVhmrSettings(**node, o.rig->haptic->kinematics());
  if (!settings) return std::unexpected(settings.error());
  o.masker.emplace(std::move(settings->device), std::move(settings->tool), settings->handMarginPx);
  vision::KeyColorParams key;
  if (const ParamNode* seg = config.find("vision"); seg != nullptr && seg->find("segmentation") != nullptr) {
    auto parsed = vision::KeyColorParams::parse(*seg->find("segmentation"));
    if (!parsed) return std::unexpected(parsed.error());
    key = *parsed;
  }
  o.segmenter.emplace(key);
  return {};
}

Status openTracking(const ParamNode& config, Opened& o) {
  auto product = product::ProductModel::parse(config);
  if (!product) return std::unexpected(product.error());
  if (!product->board) return config.error("bench vhmr tracks the board: the config needs `board:`");
  if (const ParamNode* node = config.find("tracking")) {
    auto parsed = tracking::parseTrackingConfig(*node);
    if (!parsed) return std::unexpected(parsed.error());
    o.trackingConfig = *parsed;
  }
  for (bool twoCores : {true, false}) {
    auto detect = tracking::DetectStage::create(o.trackingConfig, twoCores);
    if (!detect) return std::unexpected(detect.error());
    (twoCores ? o.tracker : o.oneCoreTracker)
        .emplace(std::move(*detect), *product->board, o.rig->camera->calibration(), o.trackingConfig);
  }
  return {};
}

Status open(const VhmrBenchOptions& args, const Composition& c, const ParamNode& config, const ibr::SceneDataset& ds,
            Opened& o) {
  auto rig = c.openRig(config, args.out + "/run");
  if (!rig) return std::unexpected(rig.error());
  o.rig.emplace(std::move(*rig));
  if (auto s = openTracking(config, o); !s) return s;
  if (auto s = openMaskers(config, o); !s) return s;
  // The file display has no GL surface of its own: the compositor draws headless, as in `imp run`.
  if (o.rig->gpu() == nullptr) {
    auto headless = c.headlessGpu(args.platform);
    if (!headless) return std::unexpected(headless.error());
    o.rig->headlessGpu = std::move(*headless);
  }
  GpuSurface* gpu = o.rig->gpu();
  const StereoCalibration& calibration = o.rig->camera->calibration();
  auto compositor = render::Compositor::create(*gpu, false, calibration, o.noProduct, {});
  if (!compositor) return std::unexpected(compositor.error());
  o.compositor = std::move(*compositor);
  auto ibr = ibr::IbrRenderer::create(calibration, ds.proxy, static_cast<int>(std::max<std::size_t>(1, ds.views.size())));
  if (!ibr) return std::unexpected(ibr.error());
  o.ibr = std::move(*ibr);
  if (auto s = o.ibr->addDataset(ds); !s) return s;
  if (auto s = o.compositor->enableVhmr(*o.ibr, o.masker->tool()); !s) return s;
  auto haptics = pipeline::makeHapticLoop(config, *o.rig, {});
  if (!haptics) return std::unexpected(haptics.error());
  o.haptics = std::move(*haptics);
  if (auto s = o.rig->camera->start(); !s) return s;
  if (auto s = o.rig->haptic->start(); !s) return s;
  return o.haptics ? o.haptics->start() : Status{};
}

// The haptic side's sample for this frame, as the frame loop takes it: the haptic loop's
// latest (S from its physics), or with no loop configured the device's state, S = 0.
Result<vhmr::HapticSample> hapticSample(Opened& o) {
  if (o.haptics) return pipeline::sampleFromHapticFrame(o.haptics->latest());
  auto state = o.rig->haptic->readState();
  if (!state) return std::unexpected(state.error());
  return vhmr::sampleFromState(*state);
}

struct EyeWork {
  vhmr::EyeMasks masks;
  cv::Mat hand;
  render::VhmrEye vhmr;
};

double squaredError(const cv::Vec3b& a, const cv::Vec3b& b) {
  double e = 0;
  for (int k = 0; k < 3; ++k) e += (double(a[k]) - b[k]) * (double(a[k]) - b[k]);
  return e;
}

// Against the truth, after the fact: the device pixels that should show background, and
// the pixels the hand was seen on before it was moved by S (the holes the IBR refills).
void score(const cv::Mat& finalBgr, const cv::Mat& raw, const EyeTruth& truth, const cv::Mat& overlay, VhmrFigures& f) {
  const cv::Mat device = toMat(truth.deviceMask), background = toMat(truth.background);
  const cv::Mat hand = toMat(truth.handMask);
  for (int y = 0; y < finalBgr.rows; ++y)
    for (int x = 0; x < finalBgr.cols; ++x) {
      const bool drawnOver = !overlay.empty() && overlay.at<std::uint8_t>(y, x) != 0;
      if (!hand.empty() && hand.at<std::uint8_t>(y, x) != 0 && !drawnOver) {
        f.sqErrVacated += squaredError(finalBgr.at<cv::Vec3b>(y, x), background.at<cv::Vec3b>(y, x));
        ++f.vacated;
      }
      if (device.at<std::uint8_t>(y, x) == 0) continue;
      ++f.truthDevice;
      if (drawnOver) continue;  // the tool or the hand is drawn there
      const cv::Vec3b c = finalBgr.at<cv::Vec3b>(y, x), b = background.at<cv::Vec3b>(y, x), r = raw.at<cv::Vec3b>(y, x);
      int dFinal = 0, dRaw = 0, rawVsBg = 0;
      for (int k = 0; k < 3; ++k) {
        const double e = double(c[k]) - b[k], er = double(r[k]) - b[k];
        f.sqErr += e * e;
        f.sqErrRaw += er * er;
        dFinal += std::abs(int(c[k]) - int(b[k]));
        dRaw += std::abs(int(c[k]) - int(r[k]));
        rawVsBg += std::abs(int(r[k]) - int(b[k]));
      }
      ++f.scored;
      if (rawVsBg < kVisibleDiff) continue;
      ++f.deviceDiffering;
      if (dRaw < dFinal) ++f.deviceVisible;  // nearer the device than the background
    }
}

class BenchRun {
 public:
  BenchRun(const VhmrBenchOptions& args, Opened& o) : args_(args), o_(o) {}
  Status frame(std::uint64_t index, const StereoFrame& f);
  Status writeFigures(const StereoFrame& f);
  void finish() {
    if (twoCoreRuns_ > 0) figures.rightEyeOnWorkerPct = 100.0 * twoCores_.rightEyesOnWorker() / twoCoreRuns_;
  }
  VhmrFigures figures;

 private:
  Result<CompositedFrame> composite(const StereoFrame& f, bool vhmr, double& ms);
  void alignHand(const FrameTruth& truth, int eye);
  struct EyeTimes {
    double wallMs = 0, segmentMs = 0, masksMs = 0;  // stage times summed over the eyes
  };
  Result<EyeTimes> eyeStages(const StereoFrame& f, const vhmr::HapticSample& sample, EyePair& pair, EyeWork* eyes);

  const VhmrBenchOptions& args_;
  Opened& o_;
  EyeWork eyes_[2], oneCoreEyes_[2];
  Eigen::Isometry3d T_cam_board_[2];
  // The eyes as VhmrStage runs them (two cores), and the same work on one for the baseline.
  EyePair twoCores_{true}, oneCore_{false};
  std::uint64_t twoCoreRuns_ = 0;
};

// Each eye's hand segmentation and masks on `pair`, as VhmrStage::prepare runs them.
Result<BenchRun::EyeTimes> BenchRun::eyeStages(const StereoFrame& f, const vhmr::HapticSample& sample, EyePair& pair,
                                               EyeWork* eyes) {
  const StereoCalibration& cal = o_.rig->camera->calibration();
  double segmentMs[2] = {0, 0}, masksMs[2] = {0, 0};
  Status status[2];
  auto work = [&](int e) {
    const ImageView& image = e == 0 ? f.left : f.right;
    const TimestampNs tSegment = monotonicNowNs();
    eyes[e].hand.create(image.height, image.width, CV_8U);
    status[e] = o_.segmenter->segment(image, toView(eyes[e].hand, PixelFormat::Gray8));
    const TimestampNs tMasks = monotonicNowNs();
    o_.masker->build(e == 0 ? cal.left : cal.right, T_cam_board_[e], eyes[e].hand, sample, eyes[e].masks);
    eyes[e].vhmr = render::vhmrEyeFrom(eyes[e].masks, T_cam_board_[e], o_.masker->tool().present);
    segmentMs[e] = nsToSeconds(tMasks - tSegment) * 1e3;
    masksMs[e] = msSince(tMasks);
  };
  const TimestampNs t0 = monotonicNowNs();
  pair.run(work);
  twoCoreRuns_ += pair.parallel() ? 1 : 0;
  EyeTimes t{msSince(t0), segmentMs[0] + segmentMs[1], masksMs[0] + masksMs[1]};
  for (const Status& s : status)
    if (!s) return std::unexpected(s.error());
  return t;
}

Result<CompositedFrame> BenchRun::composite(const StereoFrame& f, bool vhmr, double& ms) {
  render::SceneState scene;
  for (int e = 0; e < 2; ++e) {
    scene.eyes[e].camera = e == 0 ? f.left : f.right;
    scene.eyes[e].handMask = toView(eyes_[e].hand, PixelFormat::Gray8);
    scene.eyes[e].vhmr = vhmr ? &eyes_[e].vhmr : nullptr;
  }
  const TimestampNs t0 = monotonicNowNs();
  auto frame = o_.compositor->process(scene, f.timestampLeft, f.sequence);  // reads back: the GPU has finished
  ms = msSince(t0);
  return frame;
}

// The true stylus handle's middle in this eye, pixels: the truth's camera, device base and
// joint angles through the device's own chain and the tool model's handle.
Eigen::Vector2d trueHandlePx(const FrameTruth& truth, const EyeTruth& eye, const KinematicChain& chain,
                             const vhmr::ToolModel& tool, const CameraIntrinsics& intrinsics) {
  Eigen::Isometry3d T_base_tip = linkPoses(chain, truth.deviceJoints).back();
  T_base_tip.translate(chain.links.back().end);
  const Eigen::Vector3d handleMid = (tool.handle.from + tool.handle.to) / 2;
  return calibration::projectDistorted(intrinsics, eye.T_cam_board * truth.T_board_deviceBase * T_base_tip * handleMid);
}

// The drawn hand on the drawn handle against the seen hand on the true handle, from the
// masks (runtime/bench/hand_alignment.hpp); frames without a hand in view are left out.
void BenchRun::alignHand(const FrameTruth& truth, int e) {
  const EyeTruth& eye = e == 0 ? truth.left : truth.right;
  if (!truth.devicePresent || eye.handMask.empty()) return;
  const StereoCalibration& cal = o_.rig->camera->calibration();
  const vhmr::EyeMasks& m = eyes_[e].masks;
  const Eigen::Vector2d handle =
      trueHandlePx(truth, eye, o_.rig->haptic->kinematics(), o_.masker->tool(), e == 0 ? cal.left : cal.right);
  const auto a = handAlignment(eyes_[e].hand, toMat(eye.handMask), vhmr::wholePixels(m.shiftPx),
                                      m.virtualHandlePx, handle);
  if (!a) return;
  figures.misalignBefore.push_back(a->beforePx);
  figures.misalignAfter.push_back(a->afterPx);
  ++figures.handAligned;
}

// What the frame loop would run, timed (CPU), composited twice (VHMR on, then plain
// video on the same frame for the GPU cost's baseline), then scored against the truth.
// Each stage is run twice on the same input, as the frame loop runs it (each stage's two
// eyes on two cores) and one eye after the other (the one-core baseline), which of the
// two first taking turns so that neither always finds the caches warm; the two-core
// run's results are composited and scored, and the baseline's must equal them.
Status BenchRun::frame(std::uint64_t index, const StereoFrame& f) {
  const bool baselineFirst = index % 2 == 0;
  double trackMs = 0, trackOneCoreMs = 0;
  const tracking::TrackingResult *r = nullptr, *rOneCore = nullptr;
  for (int pass = 0; pass < 2; ++pass) {
    const bool baseline = (pass == 0) == baselineFirst;
    const TimestampNs t0 = monotonicNowNs();
    (baseline ? rOneCore : r) = (baseline ? o_.oneCoreTracker : o_.tracker)->process(f).result;
    (baseline ? trackOneCoreMs : trackMs) = msSince(t0);
  }
  if (r == nullptr || r->lost) return {};  // no pose: plain video, nothing to score
  figures.baselineDiffers += rOneCore == nullptr || !rOneCore->T_camL_board.isApprox(r->T_camL_board, 1e-12);
  // Not timed: the sim device steps its arm at 1 kHz up to the frame's time inside
  // readState(); the frame loop reads a latest-value slot the haptic loop filled.
  auto sample = hapticSample(o_);
  if (!sample) return std::unexpected(sample.error());
  if (!sample->valid) return {};  // the haptic loop's first tick is still to come: plain video
  figures.separationMm.push_back(sample->separation.norm() * 1e3);
  const StereoCalibration& cal = o_.rig->camera->calibration();
  T_cam_board_[0] = r->T_camL_board;
  T_cam_board_[1] = cal.T_camR_camL() * r->T_camL_board;
  Result<EyeTimes> one, two;
  if (baselineFirst) one = eyeStages(f, *sample, oneCore_, oneCoreEyes_), two = eyeStages(f, *sample, twoCores_, eyes_);
  else two = eyeStages(f, *sample, twoCores_, eyes_), one = eyeStages(f, *sample, oneCore_, oneCoreEyes_);
  if (!one) return std::unexpected(one.error());
  if (!two) return std::unexpected(two.error());
  for (int e = 0; e < 2; ++e)
    figures.baselineDiffers += cv::norm(eyes_[e].masks.repaint, oneCoreEyes_[e].masks.repaint, cv::NORM_INF) > 0;
  for (const EyeWork& eye : eyes_) figures.handPixels += static_cast<std::size_t>(cv::countNonZero(eye.hand));
  double onMs = 0, offMs = 0;
  auto on = composite(f, true, onMs);
  if (!on) return std::unexpected(on.error());
  for (int e = 0; e < 2; ++e) {
    cv::Mat finalBgr;
    cv::cvtColor(toMat(e == 0 ? on->left : on->right), finalBgr, cv::COLOR_RGBA2BGR);
    const EyeTruth& truth = e == 0 ? f.truth->left : f.truth->right;
    if (!truth.deviceMask.empty() && !truth.background.empty())
      score(finalBgr, toMat(e == 0 ? f.left : f.right), truth, eyes_[e].masks.overlay, figures);
    alignHand(*f.truth, e);
    figures.ibrTriangles += o_.compositor->lastIbrStats(e).drawnTriangles;
  }
  if (index == static_cast<std::uint64_t>(args_.frames / 2))
    if (auto s = writeFigures(f); !s) return s;
  if (!composite(f, false, offMs)) return fail(ErrorCode::Io, "bench vhmr: the plain composite failed");
  // The first tracked frames warm caches and allocate: scored, but not timed.
  if (figures.trackedFrames >= static_cast<std::size_t>(args_.warmup)) {
    figures.trackMs.push_back(trackMs);
    figures.segmentMs.push_back(two->segmentMs);
    figures.masksMs.push_back(two->masksMs);
    figures.cpuMs.push_back(trackMs + two->wallMs);
    figures.cpuOneCoreMs.push_back(trackOneCoreMs + one->wallMs);
    figures.ibrMs.push_back(onMs);
    figures.plainMs.push_back(offMs);
    figures.ibrOwnMs.push_back(onMs - offMs);  // the same frame with and without: the IBR's own time
  }
  ++figures.trackedFrames;
  return {};
}

cv::Mat captioned(const cv::Mat& bgr, const std::string& text) {
  cv::Mat out = bgr.clone();
  cv::rectangle(out, {0, 0, out.cols, 22}, cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(out, text, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return out;
}

// Fig. 3.6: the IBR against the true background with the blend field; Fig. 6.8 a1-a3.
Status BenchRun::writeFigures(const StereoFrame& f) {
  ibr::IbrView view;
  view.T_cam_board = T_cam_board_[0];
  view.removalMask = toView(eyes_[0].masks.repaint, PixelFormat::Gray8);
  auto rebuilt = o_.ibr->render(view);
  if (!rebuilt) return std::unexpected(rebuilt.error());
  view.output = ibr::IbrOutput::BlendField;
  auto blend = o_.ibr->render(view);
  if (!blend) return std::unexpected(blend.error());
  const cv::Mat truth = toMat(f.truth->left.background).clone();
  const cv::Mat diff = ibr::differenceFigure(truth, *rebuilt, *blend, "IBR over B vs the true background");
  view.output = ibr::IbrOutput::Background;
  view.live = f.left;
  auto removed = o_.ibr->render(view);
  if (!removed) return std::unexpected(removed.error());
  double ms = 0;
  auto final = composite(f, true, ms);
  if (!final) return std::unexpected(final.error());
  cv::Mat finalBgr;
  cv::cvtColor(toMat(final->left), finalBgr, cv::COLOR_RGBA2BGR);
  cv::Mat sheet;
  cv::hconcat(std::vector<cv::Mat>{captioned(toMat(f.left), "a1 raw"),
                                   captioned(ibr::rgbaToBgr(*removed), "a2 device removed (IBR over B)"),
                                   captioned(finalBgr, "a3 final: tool, hand shifted by S")},
              sheet);
  for (const auto& [name, image] : {std::pair{"/difference.png", diff}, std::pair{"/contact_sheet.png", sheet}})
    if (auto s = files::writeImage(args_.out + name, image); !s) return s;
  return {};
}

double psnrOf(double sqErr, std::size_t values) {
  if (values == 0) return std::nan("");
  const double mse = sqErr / static_cast<double>(values);
  return mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : 99.0;
}

Json quantiles(const SampleSeries& s) { return {{"p50", fixed(s.quantile(0.5), 2)}, {"p99", fixed(s.quantile(0.99), 2)}}; }

Json separationJson(const VhmrFigures& f) {
  return {{"source", f.separationFromHaptics ? "the haptic loop's physics (haptics: in the config)"
                                             : "none: no haptics: in the config, S = 0"},
          {"mm_p50", fixed(f.separationMm.quantile(0.5), 2)},
          {"mm_max", fixed(f.separationMm.quantile(1.0), 2)}};
}

Json figuresJson(const VhmrFigures& f, const VhmrBenchOptions& args) {
  // null, not 0, where no device pixel was scored: nothing seen is not nothing visible.
  const Json visible = f.deviceDiffering > 0 ? fixed(100.0 * f.deviceVisible / f.deviceDiffering, 3) : Json(nullptr);
  Json ibrMs = {{"p50", fixed(f.ibrOwnMs.quantile(0.5), 2)},
                {"p99", fixed(f.ibrOwnMs.quantile(0.99), 2)},
                {"composite_vhmr_p50", fixed(f.ibrMs.quantile(0.5), 2)},
                {"composite_plain_p50", fixed(f.plainMs.quantile(0.5), 2)},
                {"composite_vhmr_p99", fixed(f.ibrMs.quantile(0.99), 2)},
                {"gpu", "llvmpipe (Mesa software rasteriser): per frame, the wall time of the compositor with VHMR "
                        "minus plain video on the same frame, read back (a negative one, noise, counts as 0); its p50 and p99; "
                        "no GPU timer queries"}};
  return Json{{"frames_scored", f.trackedFrames},
              {"frames_timed", f.cpuMs.size()},  // the scored frames after --warmup
              {"images", f.images},
              {"proxy_vertices", f.proxyVertices},
              {"camouflage_psnr_db", fixed(psnrOf(f.sqErr, 3 * f.scored), 2)},
              {"plain_video_psnr_db", fixed(psnrOf(f.sqErrRaw, 3 * f.scored), 2)},
              {"device_pixels_visible_pct", visible},
              {"device_pixels_scored", f.scored},
              {"misalignment_px_p95", fixed(f.misalignAfter.quantile(0.95), 2)},
              {"misalignment_uncompensated_px_p95", fixed(f.misalignBefore.quantile(0.95), 2)},
              {"misalignment_eyes_scored", f.handAligned},  // eye views with the hand in sight
              {"hand_vacated_psnr_db", fixed(psnrOf(f.sqErrVacated, 3 * f.vacated), 2)},
              {"hand_vacated_pixels", f.vacated},
              {"ibr_ms", ibrMs},
              {"cpu_frame_ms", quantiles(f.cpuMs)},  // each stage's eyes on two cores, as the frame loop runs them
              {"cpu_frame_one_core_ms", quantiles(f.cpuOneCoreMs)},  // the same stages, one eye after the other
              {"cpu_frame_p99_ratio_to_one_core", fixed(f.cpuMs.quantile(0.99) / f.cpuOneCoreMs.quantile(0.99), 2)},
              {"one_core_results_differ", f.baselineDiffers},  // must be 0: the same poses and masks
              {"right_eye_on_second_core_pct", fixed(f.rightEyeOnWorkerPct, 1)},
              {"cpu_stages_ms", {{"tracking", quantiles(f.trackMs)},
                                 {"hand_segmentation", quantiles(f.segmentMs)},
                                 {"vhmr_masks", quantiles(f.masksMs)}}},
              {"hand_pixels_per_eye", f.trackedFrames > 0 ? f.handPixels / (2 * f.trackedFrames) : 0},
              {"ibr_triangles_per_eye", f.trackedFrames > 0 ? f.ibrTriangles / (2 * f.trackedFrames) : 0},
              {"separation", separationJson(f)},
              {"pngs", {args.out + "/difference.png", args.out + "/contact_sheet.png"}}};
}

void printTable(const Json& j) {
  std::printf("imp bench vhmr: %s frames, %s captured images, proxy of %s vertices\n",
              j["frames_scored"].dump().c_str(), j["images"].dump().c_str(), j["proxy_vertices"].dump().c_str());
  std::printf("  camouflage PSNR (device region)   %8s dB   (plain video %s dB)   target >= 30\n",
              j["camouflage_psnr_db"].dump().c_str(), j["plain_video_psnr_db"].dump().c_str());
  std::printf("  device pixels still visible       %8s %%    target <= 0.5\n", j["device_pixels_visible_pct"].dump().c_str());
  std::printf("  misalignment p95 (hand on handle) %8s px   (uncompensated %s px)   target <= 2\n",
              j["misalignment_px_p95"].dump().c_str(), j["misalignment_uncompensated_px_p95"].dump().c_str());
  std::printf("  where the hand was seen, refilled %8s dB   (%s pixels)\n", j["hand_vacated_psnr_db"].dump().c_str(),
              j["hand_vacated_pixels"].dump().c_str());
  std::printf("  S: p50 %s mm, max %s mm, from %s\n", j["separation"]["mm_p50"].dump().c_str(),
              j["separation"]["mm_max"].dump().c_str(), j["separation"]["source"].get<std::string>().c_str());
  std::printf("  IBR cost p50 / p99 (llvmpipe)     %s / %s ms\n", j["ibr_ms"]["p50"].dump().c_str(),
              j["ibr_ms"]["p99"].dump().c_str());
  std::printf("  CPU frame p99 (track+segment+masks) %6s ms   target <= 5 at 90 Hz\n", j["cpu_frame_ms"]["p99"].dump().c_str());
  std::printf("    the same, one eye after the other   %6s ms   (ratio %s; results differing: %s)\n",
              j["cpu_frame_one_core_ms"]["p99"].dump().c_str(), j["cpu_frame_p99_ratio_to_one_core"].dump().c_str(),
              j["one_core_results_differ"].dump().c_str());
  std::printf("    VHMR masks p99, both eyes' CPU time %6s ms   (tracking %s, hand segmentation %s)\n",
              j["cpu_stages_ms"]["vhmr_masks"]["p99"].dump().c_str(), j["cpu_stages_ms"]["tracking"]["p99"].dump().c_str(),
              j["cpu_stages_ms"]["hand_segmentation"]["p99"].dump().c_str());
  std::printf("  PNGs: %s\n", j["pngs"].dump().c_str());
}

// Each frame through the bench's stages, the camera's frames scored against its truth.
Status runFrames(const VhmrBenchOptions& args, Opened& o, BenchRun& run) {
  pipeline::FrameSourceOptions source;
  source.frames = static_cast<std::uint64_t>(args.frames);
  source.endAtRecordingEnd = false;  // the sim camera renders every frame asked for
  source.needTruth = true;
  source.tool = "bench vhmr";
  auto pulled = pipeline::pullFrames(*o.rig->camera, source, [&](std::uint64_t i, const StereoFrame& f) -> Result<pipeline::FrameAction> {
    if (auto s = run.frame(i, f); !s) return std::unexpected(s.error());
    if (!args.json) std::fprintf(stderr, "\rimp bench vhmr: frame %llu of %d", static_cast<unsigned long long>(i + 1), args.frames);
    return pipeline::FrameAction::Next;
  });
  if (!args.json) std::fprintf(stderr, "\n");
  if (!pulled) return std::unexpected(pulled.error());
  return {};
}

}  // namespace

Status runVhmrBench(const VhmrBenchOptions& args, const Composition& c) {
  std::filesystem::create_directories(args.out);
  auto ds = dataset(args, c);
  if (!ds) return std::unexpected(ds.error());
  auto config = config::loadRunConfig(args.config);
  if (!config) return std::unexpected(config.error());
  config::setPace(*config, "fast");
  Opened o;
  if (auto s = open(args, c, *config, *ds, o); !s) return s;
  BenchRun run(args, o);
  run.figures.images = ds->views.size();
  run.figures.proxyVertices = ds->proxy.vertices.size();
  run.figures.separationFromHaptics = o.haptics != nullptr;
  if (auto s = runFrames(args, o, run); !s) return s;
  if (o.haptics) o.haptics->stop();
  run.finish();
  const Json j = figuresJson(run.figures, args);
  if (args.json) std::cout << formatJson(j) << "\n";
  else printTable(j);
  return {};
}

}  // namespace imp::bench
