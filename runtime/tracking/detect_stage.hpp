#pragma once
// Tag detection over one stereo frame: each eye's grey image searched by its own ROI
// detector (regions around the last tags and around the tags the pose stage expects,
// the whole frame when allowed and due, else a scan tile). Degraded, the eyes take turns
// at the scan tile. Images and numbers in, detections and their cost out; no devices.
// The eyes are searched at once, on two cores (runtime/core/eye_pair.hpp).
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "hal/stereo_camera.hpp"
#include "runtime/core/eye_pair.hpp"
#include "runtime/tracking/roi_tag_detector.hpp"
#include "runtime/tracking/tracking_config.hpp"

namespace imp::tracking {

struct DetectInput {
  const StereoFrame& frame;
  bool allowFullFrame = true;  // the frame loop's deadline allows a full-frame search
  std::uint64_t frameIndex = 0;  // which eye scans its tile this frame when degraded
  // Per eye: the tags the pose stage expects in view (may be null).
  const std::vector<TagDetection>* expected[2] = {nullptr, nullptr};
};

struct DetectOutput {
  const std::vector<TagDetection>* tags[2] = {nullptr, nullptr};  // null: eye gone or detection failed
  std::size_t tagCount = 0;
  bool searchedFullFrame = false;  // some eye searched its whole frame
  double detectorMs = 0;           // the tag search alone, both eyes (not the grey conversion)
  std::size_t searchedPixels = 0, framePixels = 0;
};

class DetectStage {
 public:
  // `eyesInParallel` false: the eyes one after the other on the caller's thread (a
  // benchmark's one-core baseline); the detections are the same.
  static Result<DetectStage> create(const TrackingConfig& config, bool eyesInParallel = true);
  // The detections stay valid until the next process().
  DetectOutput process(const DetectInput& input);
  const RoiStats& stats(int eye) const { return detectors_[eye]->stats(); }

 private:
  struct EyeResult {
    const std::vector<TagDetection>* tags = nullptr;
    double detectorMs = 0;
    std::size_t searchedPixels = 0, framePixels = 0;
  };
  EyeResult detectEye(int eye, const DetectInput& input);

  std::unique_ptr<RoiTagDetector> detectors_[2];
  cv::Mat gray_[2];
  std::unique_ptr<EyePair> eyes_;  // a pointer: the stage moves, the pair's thread holds its address
};

}  // namespace imp::tracking
