#include "runtime/vhmr/hand_shift.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "runtime/core/lens_model.hpp"

namespace imp::vhmr {

Eigen::Vector2d projectSeparation(const CameraIntrinsics& intr, const Eigen::Vector3d& originCam,
                                  const Eigen::Vector3d& separationCam, double nearM) {
  const Eigen::Vector3d tip = originCam + separationCam;
  if (originCam.z() < nearM || tip.z() < nearM) return Eigen::Vector2d::Zero();
  return calibration::projectDistorted(intr, tip) - calibration::projectDistorted(intr, originCam);
}

void shiftMask(const cv::Mat& hand, const Eigen::Vector2d& shiftPx, cv::Mat& out) {
  if (hand.empty()) {
    out.release();
    return;
  }
  const cv::Point d = wholePixels(shiftPx);
  out.create(hand.size(), hand.type());
  out.setTo(0);
  // The overlap of the source rectangle and the moved one.
  const cv::Rect all(0, 0, hand.cols, hand.rows);
  const cv::Rect dst = (all + d) & all;
  if (dst.empty()) return;
  hand(dst - d).copyTo(out(dst));
}

}  // namespace imp::vhmr
