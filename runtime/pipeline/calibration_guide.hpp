#pragma once
// The AR guidance of the haptic calibration (dissertation §6.3.2): in the HMD view, the
// board corner the user is asked for flashes as a red ring, with a cross-hair on the
// exact point; the corners already sampled are green dots, the skipped ones grey
// crosses. The board is tracked in each frame as the frame loop tracks it
// (tracking::FrameTracker), and the marks are projected
// through that pose: the guide shows only what the pipeline saw, never the
// simulator's ground truth. While the board is not tracked, the view says so.
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <string>

#include "hal/stereo_camera.hpp"
#include "runtime/haptics/calibration_session.hpp"
#include "runtime/tracking/frame_tracker.hpp"

namespace imp::pipeline {

struct GuideSettings {
  double flashHz = 2;          // the ring's blink rate
  double ringRadiusM = 0.008;  // drawn as a circle of this radius at the corner's depth
  double minRadiusPx = 9;
};

// What the guide shows in one frame: every point, which one is asked for (== size:
// none, all done) and the samples it has; the time drives the flashing.
struct GuideScene {
  std::span<const haptics::CalibrationPoint> points;
  std::size_t asked = 0;
  double timeS = 0;
};

// The ring's phase: lit for the first 60 % of each period, so it blinks but is
// mostly visible.
bool ringLit(double timeS, double flashHz);

// Draws the marks of `scene` on one eye's BGR image, seen from `T_cam_board`; `tracked`
// false draws only the caption that the board is not in view.
void drawCalibrationGuide(cv::Mat& bgr, const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& T_cam_board,
                          bool tracked, const GuideScene& scene, const GuideSettings& settings = {});

class CalibrationGuide {
 public:
  CalibrationGuide(const product::Board& board, const StereoCalibration& calibration,
                   const tracking::TrackingConfig& tracking, tracking::DetectStage detect, GuideSettings settings = {});

  // Tracks the board in `frame` and returns both eyes annotated (a gone eye is black
  // with its caption); valid until the next call.
  std::array<ImageView, 2> process(const StereoFrame& frame, const GuideScene& scene);

  const GuideSettings& settings() const { return settings_; }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t trackedFrames() const { return tracked_; }
  // The board pose of the last frame (T_camL_board), when it was tracked.
  std::optional<Eigen::Isometry3d> lastPose() const { return lastPose_; }

 private:
  tracking::FrameTracker tracker_;
  StereoCalibration calibration_;
  GuideSettings settings_;
  cv::Mat composed_[2];
  std::uint64_t frames_ = 0, tracked_ = 0;
  std::optional<Eigen::Isometry3d> lastPose_;
};

}  // namespace imp::pipeline
