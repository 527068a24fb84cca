#pragma once
// The board tracked frame after frame as the frame loop tracks it, for the tools that
// run without the loop (capture-scene, bench vhmr, the haptic calibration's guide):
// DetectStage with the ROI hints of the last pose, then PoseStage - every frame, with
// the whole-frame search always allowed (no frame deadline to keep).
#include <optional>

#include "runtime/tracking/detect_stage.hpp"
#include "runtime/tracking/pose_stage.hpp"

namespace imp::tracking {

class FrameTracker {
 public:
  FrameTracker(DetectStage detect, const product::Board& board, const StereoCalibration& calibration,
               const TrackingConfig& config)
      : detect_(std::move(detect)), pose_(board, calibration, config) {}

  // The pose stage's output for this frame (pointers valid until the next call).
  const PoseOutput& process(const StereoFrame& frame);

 private:
  DetectStage detect_;
  PoseStage pose_;
  std::optional<PoseOutput> last_;
  std::uint64_t frames_ = 0;
};

}  // namespace imp::tracking
