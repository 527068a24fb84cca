#pragma once
// The tracking logic of dissertation Fig. 3.1 over a multi-marker board: stereo
// when board tags are seen by both cameras, mono when by one, and - when by none -
// the last pose held and flagged lost. Detected corners are undistorted once, a
// linear solution starts LM, and the result is T_camL_board either way.
#include <span>
#include <string>
#include <vector>

#include "hal/stereo_camera.hpp"
#include "runtime/tracking/apriltag_detector.hpp"
#include "runtime/core/product/board.hpp"
#include "runtime/tracking/pose_estimator.hpp"

namespace imp::tracking {

enum class TrackingMode { Stereo, MonoLeft, MonoRight, Lost };
const char* toString(TrackingMode mode);

struct TrackerSettings {
  bool refine = true;  // LM after the linear solution
  LmSettings lm;
};

struct TrackingResult {
  TrackingMode mode = TrackingMode::Lost;
  bool lost = true;  // true: T_camL_board is the last pose held (or identity if never tracked)
  bool everTracked = false;
  Eigen::Isometry3d T_camL_board = Eigen::Isometry3d::Identity();
  double rmsPx = 0;
  int iterations = 0;
  std::vector<int> tagsLeft, tagsRight;  // board tag ids used, per image
};

class StereoTracker {
 public:
  StereoTracker(product::Board board, const StereoCalibration& calibration, TrackerSettings settings = {});

  // Detections of the left and right images (either may be empty).
  const TrackingResult& track(std::span<const TagDetection> left, std::span<const TagDetection> right);
  const TrackingResult& last() const { return result_; }
  // Where the board's tags should be in `view` (0 left, 1 right) if the board stays
  // where it was last tracked: corners projected through the lens, for the tags that
  // face the camera and lie inside its image. Empty while lost. The ROI detector
  // searches there for tags it has not seen (uncovered by the hand, entering view).
  void predictTags(int view, std::vector<TagDetection>& out) const;
  const product::Board& board() const { return board_; }

 private:
  void collect(std::span<const TagDetection> detections, int view, std::vector<int>& ids);
  Result<Eigen::Isometry3d> linearStart(bool stereo, int monoView);

  product::Board board_;
  StereoCalibration calibration_;
  TrackerSettings settings_;
  ViewModel views_[2];
  std::vector<Observation> observations_;
  struct TagSighting {
    const product::BoardTag* tag;
    int view;
    std::array<Eigen::Vector2d, 4> pixels;
    double areaPx;
  };
  std::vector<TagSighting> sightings_;
  TrackingResult result_;
};

}  // namespace imp::tracking
