#include "runtime/vhmr/eye_masks.hpp"

#include <opencv2/imgproc.hpp>

#include "runtime/core/lens_model.hpp"
#include "runtime/vhmr/hand_shift.hpp"
#include "runtime/vhmr/mask_algebra.hpp"

namespace imp::vhmr {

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
  if (handMarginPx_ > 0 && !out.hand.empty()) {  // a square grows in two cheap 1-D passes
    const int side = 2 * handMarginPx_ + 1;
    cv::dilate(out.hand, grownHand_, cv::getStructuringElement(cv::MORPH_RECT, {side, side}));
    handToRemove = &grownHand_;
  }
  removalMask(out.device, *handToRemove, out.removal);
  overlayMask(out.virtualGraphics, out.handFront, out.overlay);
  repaintMask(out.removal, out.overlay, out.repaint);
}

}  // namespace imp::vhmr
