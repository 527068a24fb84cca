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
// The masks are kept from frame to frame and computed inside one work rectangle only -
// the union of the device's, the tool's and the hand's (grown, and moved) boxes - as a
// GPU's stencil pass touches only the fragments the geometry covers: outside it every
// mask stays 0, and the next frame clears only what this one set.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "runtime/vhmr/device_mask.hpp"
#include "runtime/vhmr/tool_model.hpp"

namespace imp::vhmr {

struct EyeMasks {
  cv::Mat device, hand, handle, notHandle, virtualGraphics, correctedHand, handFront, removal, overlay, repaint;
  cv::Mat grownHand;  // H+, the hand grown by the margin (the part of R that is hand)
  cv::Rect handBox;   // H's bounding box (empty: no hand pixel)
  // Where each kept mask may be non-zero; the next frame clears only there. `work` holds
  // the algebra's results (VG, the hand in front, R, O, B) and all the rest.
  struct Extents {
    cv::Rect device, tool, correctedHand, grownHand, work;
  } extents;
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

  // `hand` (Gray8, may be empty: no segmentation) is H of this eye. Touches nothing but
  // `out`: the two eyes may build at once.
  void build(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& T_cam_board, const cv::Mat& hand,
             const HapticSample& sample, EyeMasks& out) const;
  const ToolModel& tool() const { return tool_; }
  const DeviceModel& device() const { return device_.model(); }

 private:
  // Every mask this frame has, at the eye's size; those stamped into, 0 where the last
  // frame set them (new ones all 0). The algebra's results are cleared by combine().
  static void keepMasks(EyeMasks& out, cv::Size size, bool hasTool, bool hasHand);
  // H+ over the hand's box grown by the margin; returns that box.
  cv::Rect growHand(const cv::Mat& hand, const cv::Rect& handBox, cv::Mat& grown) const;
  // VG, CH in front of the tool, R, O and B over `work` (every input is 0 outside it),
  // and 0 where the last frame's work rectangle reached past this one.
  static void combine(EyeMasks& out, const cv::Rect& lastWork);

  DeviceMasker device_;
  ToolModel tool_;
  int handMarginPx_ = 0;
};

}  // namespace imp::vhmr
