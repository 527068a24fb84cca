#pragma once
// Capsules and boxes of a camera-frame model stamped into a Gray8 mask through the
// calibrated lens: the screen-space projection of the device's approximate geometry
// (dissertation 6.5.1) and of the virtual tool. A capsule is stamped as discs along its
// axis, each of the radius its depth gives, so lens distortion and perspective bend the
// outline as they bend the real device's; parts behind the near plane are left out.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "hal/stereo_camera.hpp"

namespace imp::vhmr {

class CapsuleRaster {
 public:
  CapsuleRaster(const CameraIntrinsics& intrinsics, double nearM = 0.02) : intr_(intrinsics), nearM_(nearM) {}

  // From a to b (camera frame, metres), `radiusM` thick, stamped with `value`.
  void capsule(cv::Mat& mask, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radiusM, int value) const;
  // The box of `size` centred on its bottom face at T_cam_box's origin (z up).
  void box(cv::Mat& mask, const Eigen::Isometry3d& T_cam_box, const Eigen::Vector3d& size, int value) const;
  // The pixels stamped so far lie inside this rectangle (clipped to the mask): what a
  // caller post-processes (the inflation's dilation) instead of the whole image.
  cv::Rect touched() const { return touched_; }

 private:
  void touch(const cv::Rect& r, const cv::Mat& mask) const;

  bool disc(cv::Mat& mask, const Eigen::Vector3d& c, double radiusM, int value) const;

  CameraIntrinsics intr_;
  double nearM_;
  mutable cv::Rect touched_;  // stamping is const on the model; the rectangle is bookkeeping
};

}  // namespace imp::vhmr
