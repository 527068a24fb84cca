#include "runtime/tracking/detect_stage.hpp"

#include <opencv2/imgproc.hpp>

#include "runtime/core/image_mat.hpp"

namespace imp::tracking {

Result<DetectStage> DetectStage::create(const TrackingConfig& config, bool eyesInParallel) {
  DetectStage stage;
  stage.eyes_ = std::make_unique<EyePair>(eyesInParallel);
  for (int e = 0; e < 2; ++e) {  // one ROI-tracking detector per eye: each follows its own images
    RoiSettings roi = config.roi;
    roi.fullFramePhase = e * roi.fullFrameEvery / 2;  // the eyes' periodic full searches half a period apart
    auto made = RoiTagDetector::create(config.detector, roi);
    if (!made) return std::unexpected(made.error());
    stage.detectors_[e] = std::move(*made);
  }
  return stage;
}

DetectStage::EyeResult DetectStage::detectEye(int e, const DetectInput& in) {
  EyeResult r;
  const ImageView& image = e == 0 ? in.frame.left : in.frame.right;
  if (image.empty()) return r;  // that eye's camera is gone: the tracker goes mono on the other
  const ImageView& other = e == 0 ? in.frame.right : in.frame.left;
  cv::cvtColor(toMat(image), gray_[e], cv::COLOR_BGR2GRAY);
  // Degraded, the eyes take turns at scanning a tile: half the cost, new tags a frame later.
  const bool tile = in.frameIndex % 2 == static_cast<std::uint64_t>(e) || other.empty();
  const TimestampNs d0 = monotonicNowNs();
  static const std::vector<TagDetection> none;
  const std::vector<TagDetection>& expected = in.expected[e] != nullptr ? *in.expected[e] : none;
  if (auto d = detectors_[e]->detect(toView(gray_[e], PixelFormat::Gray8), in.allowFullFrame, tile, expected); d)
    r.tags = *d;
  r.detectorMs = nsToSeconds(monotonicNowNs() - d0) * 1e3;
  r.searchedPixels = detectors_[e]->searchedPixels();
  r.framePixels = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  return r;
}

DetectOutput DetectStage::process(const DetectInput& in) {
  DetectOutput out;
  const std::uint64_t fullBefore = detectors_[0]->stats().fullFrames + detectors_[1]->stats().fullFrames;
  EyeResult eye[2];
  auto work = [&](int e) { eye[e] = detectEye(e, in); };
  eyes_->run(work);
  for (int e = 0; e < 2; ++e) {
    out.tags[e] = eye[e].tags;
    out.tagCount += eye[e].tags != nullptr ? eye[e].tags->size() : 0;
    out.detectorMs += eye[e].detectorMs;
    out.searchedPixels += eye[e].searchedPixels;
    out.framePixels += eye[e].framePixels;
  }
  out.searchedFullFrame = detectors_[0]->stats().fullFrames + detectors_[1]->stats().fullFrames > fullBefore;
  return out;
}

}  // namespace imp::tracking
