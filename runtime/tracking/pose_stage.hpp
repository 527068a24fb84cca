#pragma once
// The board pose of one stereo frame from its detections (dissertation Fig. 3.1:
// stereo, mono, or the last pose held), the pose shown on screen (one-euro filtered
// when configured), and where the board's tags should appear in the next frame for
// the detect stage to search. Numbers in, numbers out; no devices.
#include <optional>
#include <vector>

#include "runtime/core/product/board.hpp"
#include "runtime/tracking/pose_filter.hpp"
#include "runtime/tracking/stereo_tracker.hpp"
#include "runtime/tracking/tracking_config.hpp"

namespace imp::tracking {

struct PoseInput {
  const std::vector<TagDetection>* tags[2] = {nullptr, nullptr};  // null: nothing detected in that eye
  TimestampNs timestamp = 0;  // the frame's left timestamp, for the filter
};

struct PoseOutput {
  const TrackingResult* result = nullptr;
  Eigen::Isometry3d shown = Eigen::Isometry3d::Identity();  // T_camL_board as drawn (filtered when on)
  // Per eye: the board's tags where this pose puts them, for the next frame's detection.
  const std::vector<TagDetection>* expected[2] = {nullptr, nullptr};
};

class PoseStage {
 public:
  PoseStage(product::Board board, const StereoCalibration& calibration, const TrackingConfig& config)
      : tracker_(std::move(board), calibration, config.tracker), filter_(config.filter) {}
  // The output's pointers stay valid until the next process().
  PoseOutput process(const PoseInput& input);
  const TrackingResult& last() const { return tracker_.last(); }

 private:
  StereoTracker tracker_;
  PoseFilter filter_;
  Eigen::Isometry3d shown_ = Eigen::Isometry3d::Identity();
  std::vector<TagDetection> expected_[2];
};

}  // namespace imp::tracking
