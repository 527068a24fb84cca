#pragma once
// The virtual tool (dissertation 6.6.1, 6.8's wrench): what the participant sees in place
// of the stylus, drawn at the virtual tool pose (the physical one moved by S). Its handle
// is where the hand holds the stylus - the hand is repainted in front of the tool only
// there - and its other parts (the shaft, the business end) stay in front of the hand.
// Capsules in the tool frame (the device's stylus tip frame), metres.
//
//   vhmr:
//     tool:
//       color_rgb: [200, 170, 60]
//       handle: {from: [0, 0.03, 0.052], to: [0, 0, 0], radius: 0.009}
//       shaft:  {from: [0, 0, 0], to: [0, -0.04, -0.069], radius: 0.005}
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>

#include "hal/param_tree.hpp"
#include "hal/stereo_camera.hpp"

namespace imp::vhmr {

struct ToolCapsule {
  Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
  double radius = 0;
};

struct ToolModel {
  bool present = false;  // no `tool:`: no virtual tool, the hand is drawn as it was seen
  ToolCapsule handle, shaft;
  std::array<std::uint8_t, 3> rgb{200, 170, 60};
};

Result<ToolModel> parseToolModel(const ParamNode& node);

// The tool's silhouettes for one eye: `handle` and `notHandle` (the shaft), Gray8 0/255,
// (re)allocated to the eye's size.
void toolMasks(const ToolModel& tool, const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& T_cam_tool,
               cv::Mat& handle, cv::Mat& notHandle);
// The same stamped into masks the caller keeps at the eye's size (it only adds 255s);
// returns the rectangle that holds what it stamped (empty: none).
cv::Rect stampToolMasks(const ToolModel& tool, const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& T_cam_tool,
                        cv::Mat& handle, cv::Mat& notHandle);

}  // namespace imp::vhmr
