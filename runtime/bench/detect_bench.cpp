// `imp bench detect`: tag detection on simulated 800x600 frames of the hot-mixer
// scenario - AprilTag on the full frame, AprilTag with ROI tracking (regions from the
// last frame's tags and the tracked board's predicted ones), and OpenCV's ArUco
// (DICT_APRILTAG_36h11, sub-pixel corner refinement) on the same frames, scored
// against the renderer's ground truth.
#include "runtime/bench/detect_bench.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "hal/ground_truth.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/run_config.hpp"
#include "runtime/pipeline/frame_source.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/sample_series.hpp"
#include "runtime/tracking/roi_tag_detector.hpp"
#include "runtime/tracking/stereo_tracker.hpp"

namespace imp::bench {
namespace {

constexpr double kMatchPx = 3.0;      // a detection farther than this from the truth is a miss
constexpr double kMinSidePx = 20.0;   // the target's "tags that span >= 20 px"
constexpr int kLibraryMinWhiteBlackDiff = 5;  // apriltag_detector_create()'s default

struct EyeSample {
  cv::Mat gray;
  std::vector<TagTruth> tags;
};

Result<std::vector<EyeSample>> renderFrames(const ParamNode& config, const product::ProductModel& product, int frames,
                                            const Composition& c, StereoCalibration& calibration) {
  auto cam = c.openSimCamera(config, std::make_shared<const product::ProductModel>(product));
  if (!cam) return std::unexpected(cam.error());
  if (auto s = (*cam)->start(); !s) return std::unexpected(s.error());
  calibration = (*cam)->calibration();
  std::vector<EyeSample> samples;
  if (frames <= 0) return samples;  // (a source asked for 0 frames would run on)
  pipeline::FrameSourceOptions source;
  source.frames = static_cast<std::uint64_t>(std::max(frames, 0));
  source.endAtRecordingEnd = false;  // the sim camera renders every frame asked for
  auto pulled = pipeline::pullFrames(**cam, source, [&](std::uint64_t i, const StereoFrame& f) -> Result<pipeline::FrameAction> {
    for (int e = 0; e < 2; ++e) {
      EyeSample s;
      cv::cvtColor(toMat(e == 0 ? f.left : f.right), s.gray, cv::COLOR_BGR2GRAY);
      s.tags = e == 0 ? f.truth->left.tags : f.truth->right.tags;
      samples.push_back(std::move(s));
    }
    std::fprintf(stderr, "\rbench detect: rendering frame %llu/%d", static_cast<unsigned long long>(i + 1), frames);
    return pipeline::FrameAction::Next;
  });
  if (!pulled) return std::unexpected(pulled.error());
  std::fprintf(stderr, "\n");
  return samples;
}

struct Score {
  double totalMs = 0;
  int eligible = 0, found = 0;
  std::vector<double> cornerErr;
};

void score(const std::vector<TagTruth>& truth, const std::vector<tracking::TagDetection>& found, Score& s) {
  for (const TagTruth& t : truth) {
    if (!t.inView || t.occluded || t.sidePx < kMinSidePx) continue;
    ++s.eligible;
    for (const auto& d : found) {
      if (d.id != t.id) continue;
      double worst = 0;
      for (int c = 0; c < 4; ++c) worst = std::max(worst, (d.cornersPx[c] - t.cornersPx[c]).norm());
      if (worst > kMatchPx) continue;
      ++s.found;
      for (int c = 0; c < 4; ++c) s.cornerErr.push_back((d.cornersPx[c] - t.cornersPx[c]).norm());
      break;
    }
  }
}

double p95(std::vector<double> v) { return v.empty() ? NAN : quantile(std::move(v), 0.95); }

// ArUco's DICT_APRILTAG_36h11 codes are AprilTag's bitmaps turned by 180 degrees,
// so its clockwise-from-top-left corners are, in AprilTag's frame, bottom-right,
// bottom-left, top-left, top-right; AprilTag's order is bottom-left, bottom-right,
// top-right, top-left (checked against the renderer's ground truth).
std::vector<tracking::TagDetection> detectAruco(const cv::Mat& gray, const cv::Ptr<cv::aruco::Dictionary>& dict,
                                               const cv::Ptr<cv::aruco::DetectorParameters>& params) {
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(gray, dict, corners, ids, params);
  std::vector<tracking::TagDetection> out(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    out[i].id = ids[i];
    constexpr int kFromAruco[4] = {1, 0, 3, 2};
    for (int c = 0; c < 4; ++c) out[i].cornersPx[c] = {corners[i][kFromAruco[c]].x, corners[i][kFromAruco[c]].y};
  }
  return out;
}

}  // namespace

Result<DetectBenchResult> measureDetect(const ParamNode& config, int frames, const tracking::DetectorSettings& detector,
                                        const Composition& c) {
  auto product = product::ProductModel::parse(config);
  if (!product) return std::unexpected(product.error());
  StereoCalibration calibration;
  auto samples = renderFrames(config, *product, frames, c, calibration);
  if (!samples) return std::unexpected(samples.error());
  // ROI tracking as the frame loop runs it: the tracker's pose predicts where the board's
  // tags not seen in the last frame should be (tracking itself is not timed here).
  std::optional<tracking::StereoTracker> tracker;
  if (product->board) tracker.emplace(std::move(*product->board), calibration);
  std::vector<tracking::TagDetection> roiFound[2], expected[2];
  auto full = tracking::AprilTagDetector::create(detector);
  if (!full) return std::unexpected(full.error());
  tracking::DetectorSettings libraryDefaults = detector;
  libraryDefaults.minWhiteBlackDiff = kLibraryMinWhiteBlackDiff;
  auto baseline = tracking::AprilTagDetector::create(libraryDefaults);
  if (!baseline) return std::unexpected(baseline.error());
  // One ROI tracker per eye: each follows its own image sequence.
  auto roiLeft = tracking::RoiTagDetector::create(detector);
  auto roiRight = tracking::RoiTagDetector::create(detector);
  if (!roiLeft || !roiRight) return fail(ErrorCode::Internal, "cannot create the ROI detector");
  auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;

  Score scores[kDetectMethods];
  for (std::size_t i = 0; i < samples->size(); ++i) {
    EyeSample& s = (*samples)[i];
    const ImageView view = toView(s.gray, PixelFormat::Gray8);
    const int eye = static_cast<int>(i % 2);
    tracking::RoiTagDetector& roi = eye == 0 ? **roiLeft : **roiRight;
    // Each method times itself; the order rotates image by image, so that none is always
    // the first on a cold cache (or the last on one the others warmed).
    auto runMethod = [&](int m) -> Status {
      std::vector<tracking::TagDetection> aruco;
      const TimestampNs t0 = monotonicNowNs();
      Result<const std::vector<tracking::TagDetection>*> found = &aruco;
      if (m == 0) found = (*full)->detect(view);
      if (m == 1 && tracker) tracker->predictTags(eye, expected[eye]);
      if (m == 1) found = roi.detect(view, true, true, expected[eye]);
      if (m == 2) aruco = detectAruco(s.gray, dict, params);
      if (m == 3) found = (*baseline)->detect(view);
      scores[m].totalMs += (monotonicNowNs() - t0) / 1e6;
      if (!found) return std::unexpected(found.error());
      score(s.tags, **found, scores[m]);
      if (m == 1) roiFound[eye] = **found;
      return {};
    };
    for (int k = 0; k < kDetectMethods; ++k)
      if (auto st = runMethod(static_cast<int>((i / 2 + static_cast<std::size_t>(k)) % kDetectMethods)); !st)
        return std::unexpected(st.error());
    if (tracker && eye == 1) tracker->track(roiFound[0], roiFound[1]);
  }
  DetectBenchResult r;
  r.images = static_cast<int>(samples->size());
  for (int m = 0; m < kDetectMethods; ++m) {
    r.msPerFrame[m] = scores[m].totalMs / r.images;
    r.detectionRate[m] = scores[m].eligible ? static_cast<double>(scores[m].found) / scores[m].eligible : NAN;
    r.cornerErrP95[m] = p95(scores[m].cornerErr);
    r.eligible = scores[m].eligible;
  }
  r.roiFallbacks = (*roiLeft)->stats().fallbacks + (*roiRight)->stats().fallbacks;
  r.roiFullFrames = (*roiLeft)->stats().fullFrames + (*roiRight)->stats().fullFrames;
  return r;
}

std::string detectBenchJson(const DetectBenchResult& r) {
  auto obj = [](const std::array<double, kDetectMethods>& v) {
    json::Json o = json::Json::object();
    const char* names[kDetectMethods] = {"apriltag_full", "apriltag_roi", "aruco", "apriltag_full_library_defaults"};
    for (int m = 0; m < kDetectMethods; ++m) o[names[m]] = json::significant(v[m], 4);
    return o;
  };
  const json::Json j = {{"ms_per_frame", obj(r.msPerFrame)}, {"detection_rate", obj(r.detectionRate)},
                        {"corner_err_px_p95", obj(r.cornerErrP95)}, {"images", r.images},
                        {"eligible_tags", r.eligible},
                        {"method_order", "rotated frame by frame: each method first on a quarter of the frames"}};
  return json::formatJson(j, json::Layout::Block) + "\n";
}

std::string detectBenchTable(const DetectBenchResult& r) {
  std::string s = "method            ms/frame  detection rate  corner err p95 (px)\n";
  const char* names[kDetectMethods] = {"apriltag_full", "apriltag_roi", "aruco", "full_lib_default"};
  for (int m = 0; m < kDetectMethods; ++m) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%-17s %8.2f %14.2f%% %20.3f\n", names[m], r.msPerFrame[m], 100 * r.detectionRate[m],
                  r.cornerErrP95[m]);
    s += buf;
  }
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%d images (800x600, both eyes), %d tags in view, unoccluded and >= 20 px; ROI: %.2fx faster than full "
                "frame, %llu full-frame searches (%llu fallbacks); full frame %.2fx faster than with libapriltag's "
                "min_white_black_diff of %d\n",
                r.images, r.eligible, r.msPerFrame[0] / r.msPerFrame[1], static_cast<unsigned long long>(r.roiFullFrames),
                static_cast<unsigned long long>(r.roiFallbacks), r.msPerFrame[3] / r.msPerFrame[0], kLibraryMinWhiteBlackDiff);
  return s + buf;
}

Status runDetectBench(const DetectBenchOptions& options, const Composition& c) {
  auto config = config::loadRunConfig(options.config);
  if (!config) return std::unexpected(config.error());
  config::setPace(*config, "fast");  // the bench times detection, not the camera's rate
  auto result = measureDetect(*config, options.frames, options.detector, c);
  if (!result) return std::unexpected(result.error());
  std::cout << (options.json ? detectBenchJson(*result) : detectBenchTable(*result));
  return {};
}

}  // namespace imp::bench
