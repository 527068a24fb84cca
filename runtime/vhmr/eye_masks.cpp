#include "runtime/vhmr/eye_masks.hpp"

#include <opencv2/imgproc.hpp>

#include "runtime/core/lens_model.hpp"
#include "runtime/vhmr/hand_shift.hpp"
#include "runtime/vhmr/mask_algebra.hpp"

namespace imp::vhmr {

// H grown by the margin, over the hand's bounding box only (the rest stays 0): a square
// kernel, which OpenCV runs as two cheap 1-D passes.
void EyeMasker::growHand(const cv::Mat& hand) {
  grownHand_.create(hand.size(), CV_8U);
  grownHand_.setTo(0);
  const cv::Rect box = cv::boundingRect(hand);
  if (box.empty()) return;
  const int m = handMarginPx_;
  const cv::Rect around = (box + cv::Point(-m, -m) + cv::Size(2 * m, 2 * m)) & cv::Rect(0, 0, hand.cols, hand.rows);
  cv::Mat target = grownHand_(around);
  cv::dilate(hand(around), target, cv::getStructuringElement(cv::MORPH_RECT, {2 * m + 1, 2 * m + 1}), {-1, -1}, 1,
             cv::BORDER_CONSTANT, cv::Scalar(0));
}

void EyeMasker::build(const CameraIntrinsics& intr, const Eigen::Isometry3d& T_cam_board, const cv::Mat& hand,
                      const HapticSample& sample, EyeMasks& out) {
  device_.render(intr, T_cam_board, sample, out.device);
  out.hand = hand;  // shared, not copied: the masks live for this frame, as the hand mask does
  const Eigen::Isometry3d T_cam_base = T_cam_board * device_.model().T_board_base;
  out.T_cam_tool = T_cam_base * sample.T_base_virtualTool();
  const Eigen::Isometry3d T_cam_physical = T_cam_base * sample.T_base_tool;
  if (sample.valid && tool_.present) {
    toolMasks(tool_, intr, out.T_cam_tool, out.handle, out.notHandle);
    cv::bitwise_or(out.handle, out.notHandle, out.virtualGraphics);
  } else {
    out.handle.release(), out.notHandle.release(), out.virtualGraphics.release();
  }
  // S's origin is the physical tool, its tip the virtual one (6.6.2).
  const Eigen::Vector3d separationCam = T_cam_base.linear() * sample.separation;
  out.shiftPx = sample.valid ? projectSeparation(intr, T_cam_physical.translation(), separationCam)
                             : Eigen::Vector2d::Zero();
  const Eigen::Vector3d handleMid = (tool_.handle.from + tool_.handle.to) / 2;
  out.physicalHandlePx = calibration::projectDistorted(intr, T_cam_physical * handleMid);
  out.virtualHandlePx = calibration::projectDistorted(intr, out.T_cam_tool * handleMid);
  shiftMask(out.hand, out.shiftPx, out.correctedHand);
  handInFront(out.correctedHand, out.notHandle, out.handFront);
  const cv::Mat* handToRemove = &out.hand;
  if (handMarginPx_ > 0 && !out.hand.empty()) growHand(out.hand), handToRemove = &grownHand_;
  removalMask(out.device, *handToRemove, out.removal);
  overlayMask(out.virtualGraphics, out.handFront, out.overlay);
  repaintMask(out.removal, out.overlay, out.repaint);
}

}  // namespace imp::vhmr
