#include "runtime/tracking/detect_stage.hpp"

#include <opencv2/imgproc.hpp>

#include "runtime/core/image_mat.hpp"

namespace imp::tracking {

Result<DetectStage> DetectStage::create(const TrackingConfig& config) {
  DetectStage stage;
  for (int e = 0; e < 2; ++e) {  // one ROI-tracking detector per eye: each follows its own images
    RoiSettings roi = config.roi;
    roi.fullFramePhase = e * roi.fullFrameEvery / 2;  // the eyes' periodic full searches half a period apart
    auto made = RoiTagDetector::create(config.detector, roi);
    if (!made) return std::unexpected(made.error());
    stage.detectors_[e] = std::move(*made);
  }
  return stage;
}

DetectOutput DetectStage::process(const DetectInput& in) {
  DetectOutput out;
  const std::uint64_t fullBefore = detectors_[0]->stats().fullFrames + detectors_[1]->stats().fullFrames;
  const ImageView* images[2] = {&in.frame.left, &in.frame.right};
  static const std::vector<TagDetection> none;
  for (int e = 0; e < 2; ++e) {
    if (images[e]->empty()) continue;  // that eye's camera is gone: the tracker goes mono on the other
    cv::cvtColor(toMat(*images[e]), gray_[e], cv::COLOR_BGR2GRAY);
    // Degraded, the eyes take turns at scanning a tile: half the cost, new tags a frame later.
    const bool tile = in.frameIndex % 2 == static_cast<std::uint64_t>(e) || images[1 - e]->empty();
    const TimestampNs d0 = monotonicNowNs();
    const std::vector<TagDetection>& expected = in.expected[e] != nullptr ? *in.expected[e] : none;
    if (auto d = detectors_[e]->detect(toView(gray_[e], PixelFormat::Gray8), in.allowFullFrame, tile, expected); d) {
      out.tags[e] = *d;
      out.tagCount += (*d)->size();
    }
    out.detectorMs += nsToSeconds(monotonicNowNs() - d0) * 1e3;
    out.searchedPixels += detectors_[e]->searchedPixels();
    out.framePixels += static_cast<std::size_t>(images[e]->width) * static_cast<std::size_t>(images[e]->height);
  }
  out.searchedFullFrame = detectors_[0]->stats().fullFrames + detectors_[1]->stats().fullFrames > fullBefore;
  return out;
}

}  // namespace imp::tracking
