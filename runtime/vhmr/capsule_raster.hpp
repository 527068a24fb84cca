#pragma once
// Capsules and boxes of a camera-frame model stamped into a Gray8 mask through the
// calibrated lens: the screen-space projection of the device's approximate geometry
// (dissertation 6.5.1) and of the virtual tool. A capsule is cut into a few pieces along
// its axis, each stamped as the convex hull of its two end discs, each disc of the radius
// its depth gives: perspective widens the near end as it widens the real device's, and
// the pieces follow the lens distortion's bend of the axis. Parts behind the near plane
// are left out. A margin in pixels grows every outline by as much (a dilation by a disc,
// done geometrically: the discs' radii, the box hull's rounded outline).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "hal/stereo_camera.hpp"

namespace imp::vhmr {

class CapsuleRaster {
 public:
  CapsuleRaster(const CameraIntrinsics& intrinsics, double nearM = 0.02, int marginPx = 0)
      : intr_(intrinsics), nearM_(nearM), marginPx_(marginPx) {}

  // From a to b (camera frame, metres), `radiusM` thick, stamped with `value`.
  void capsule(cv::Mat& mask, const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radiusM, int value) const;
  // The box of `size` centred on its bottom face at T_cam_box's origin (z up).
  void box(cv::Mat& mask, const Eigen::Isometry3d& T_cam_box, const Eigen::Vector3d& size, int value) const;
  // The pixels stamped so far lie inside this rectangle (clipped to the mask).
  cv::Rect touched() const { return touched_; }

 private:
  void touch(const cv::Rect& fixedPointBounds, const cv::Mat& mask) const;
  // The convex hull of the discs round a and b (both in front of the near plane).
  void piece(cv::Mat& mask, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radiusM, int value) const;
  void fillHull(cv::Mat& mask, int value) const;  // the hull of outline_

  CameraIntrinsics intr_;
  double nearM_;
  int marginPx_;
  // Stamping is const on the model; the rectangle and the outline buffers are bookkeeping.
  mutable cv::Rect touched_;
  mutable std::vector<cv::Point> outline_, hull_;
};

}  // namespace imp::vhmr
