#pragma once
// Until the compositor exists, the picture of a run is the camera image with what
// the pipeline saw drawn over it: detected tags with their ids, the glove switch
// and knob state, and - on simulated frames - the true fingertip and the control
// it hovers over.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hal/ground_truth.hpp"
#include "hal/stereo_camera.hpp"
#include "runtime/tracking/apriltag_detector.hpp"

namespace imp::pipeline {

struct OverlayInfo {
  const std::vector<tracking::TagDetection>* tags = nullptr;
  const EyeTruth* truth = nullptr;
  std::string hoveredControl;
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
  std::string behaviorLine;          // the model's LCD, e.g. "ON 01:30"        // what its ray hits (left eye)
};

void drawOverlay(cv::Mat& bgr, const OverlayInfo& info);

}  // namespace imp::pipeline
