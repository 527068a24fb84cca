#pragma once
// One eye's semantic masks for one frame (dissertation 6.5, 6.6.4), from what the frame
// loop knows - the tracked board pose, the hand mask H from segmentation and the haptic
// side's latest sample - never from simulator ground truth:
//   D    the device model posed and projected, inflated
//   VG   the virtual tool's silhouette at the virtual tool pose (handle and the rest)
//   CH   H moved by the projection of S; drawn in front only off the tool's non-handle parts
//   R = D ∪ H+ (H grown by a margin: the glove's anti-aliased edge, which the segmentation
//   leaves out, would stay behind as a fringe where the hand moves away), O = VG ∪ CH,
//   B = R − O
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "runtime/vhmr/device_mask.hpp"
#include "runtime/vhmr/tool_model.hpp"

namespace imp::vhmr {

struct EyeMasks {
  cv::Mat device, hand, handle, notHandle, virtualGraphics, correctedHand, handFront, removal, overlay, repaint;
  Eigen::Vector2d shiftPx = Eigen::Vector2d::Zero();
  Eigen::Isometry3d T_cam_tool = Eigen::Isometry3d::Identity();  // the virtual tool
  // Where the hand holds the tool, projected: the physical handle (where the camera saw
  // the hand) and the virtual one (where the tool is drawn), for the misalignment figure.
  Eigen::Vector2d physicalHandlePx = Eigen::Vector2d::Zero(), virtualHandlePx = Eigen::Vector2d::Zero();
};

class EyeMasker {
 public:
  EyeMasker(DeviceModel device, ToolModel tool, int handMarginPx = 0)
      : device_(std::move(device)), tool_(std::move(tool)), handMarginPx_(handMarginPx) {}

  // `hand` (Gray8, may be empty: no segmentation) is H of this eye.
  void build(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& T_cam_board, const cv::Mat& hand,
             const HapticSample& sample, EyeMasks& out);
  const ToolModel& tool() const { return tool_; }
  const DeviceModel& device() const { return device_.model(); }

 private:
  void growHand(const cv::Mat& hand);

  DeviceMasker device_;
  ToolModel tool_;
  int handMarginPx_ = 0;
  cv::Mat grownHand_;
};

}  // namespace imp::vhmr
