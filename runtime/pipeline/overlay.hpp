#pragma once
// The picture of a run without the compositor (or under it, with render.debug_overlay):
// the camera image with what the pipeline saw drawn over it - detected tags with
// their ids, the tracked board's axes, the fingertip and the control its ray hits,
// the glove switch and knob state and the model's LCD line. Only what the stages
// produced: never the simulator's ground truth.
#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hal/stereo_camera.hpp"
#include "runtime/interaction/hand_stage.hpp"
#include "runtime/tracking/apriltag_detector.hpp"
#include "runtime/tracking/detect_stage.hpp"
#include "runtime/tracking/pose_stage.hpp"

namespace imp::pipeline {

struct OverlayInfo {
  const std::vector<tracking::TagDetection>* tags = nullptr;
  bool switchPressed = false;
  long long knobCount = 0;
  double timeS = 0;
  const char* eye = "left";
  // The tracked board, drawn as its axes (x red, y green, z blue, 5 cm).
  const char* trackingMode = nullptr;
  bool poseHeld = false;  // lost: the pose shown is the last one
  Eigen::Isometry3d T_cam_board = Eigen::Isometry3d::Identity();
  const CameraIntrinsics* intrinsics = nullptr;
  bool tipFound = false;             // the pipeline's own fingertip
  Eigen::Vector2d tipPx = Eigen::Vector2d::Zero();
  std::string pointedControl;
  std::string behaviorLine;          // the model's LCD, e.g. "ON 01:30"
};

void drawOverlay(cv::Mat& bgr, const OverlayInfo& info);

// One frame of what the stages produced (any may be null: that stage did not run).
struct OverlayInput {
  const StereoFrame& frame;
  double timeS = 0;
  const tracking::DetectOutput* detect = nullptr;
  const tracking::PoseOutput* pose = nullptr;
  const interaction::HandOutput* hand = nullptr;
  bool switchPressed = false;
  long long knobCount = 0;
  const std::string* behaviorLine = nullptr;
};

class OverlayStage {
 public:
  explicit OverlayStage(const StereoCalibration& calibration) : calibration_(calibration) {}
  // Both eyes annotated (a gone camera's eye drawn black); valid until the next call.
  std::array<ImageView, 2> process(const OverlayInput& input);

 private:
  OverlayInfo eyeInfo(const OverlayInput& in, int eye) const;
  StereoCalibration calibration_;
  cv::Mat composed_[2];
};

}  // namespace imp::pipeline
