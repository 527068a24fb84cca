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
  out.create(hand.size(), hand.type());
  out.setTo(0);
  shiftMaskWithin(hand, cv::Rect(0, 0, hand.cols, hand.rows), wholePixels(shiftPx), out);
}

cv::Rect shiftMaskWithin(const cv::Mat& hand, const cv::Rect& handBox, const cv::Point& shift, cv::Mat& out) {
  // The overlap of the box moved and the image: the source is that less the shift.
  const cv::Rect dst = (handBox + shift) & cv::Rect(0, 0, hand.cols, hand.rows);
  if (dst.empty()) return {};
  cv::Mat target = out(dst);
  hand(dst - shift).copyTo(target);
  return dst;
}

}  // namespace imp::vhmr
