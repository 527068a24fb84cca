#pragma once
// OpenCV's 5-coefficient lens model (k1 k2 p1 p2 k3) on hal's CameraIntrinsics:
// projection of camera-frame points to distorted pixels, and its inverse for
// detected pixels (the ideal pinhole pixel the ray would hit without the lens).
#include <Eigen/Core>

#include "hal/stereo_camera.hpp"

namespace imp::calibration {

inline Eigen::Vector2d distortNormalized(const Eigen::Matrix<double, 5, 1>& d, const Eigen::Vector2d& n) {
  const double x = n.x(), y = n.y(), r2 = x * x + y * y;
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  return {x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x),
          y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y};
}

inline Eigen::Vector2d projectDistorted(const CameraIntrinsics& intr, const Eigen::Vector3d& p) {
  const Eigen::Vector2d d = distortNormalized(intr.distortion, p.head<2>() / p.z());
  return {intr.K(0, 0) * d.x() + intr.K(0, 1) * d.y() + intr.K(0, 2), intr.K(1, 1) * d.y() + intr.K(1, 2)};
}

// The undistorted pixel (same K) of a distorted one, by fixed-point iteration as
// cv::undistortPoints does; exact to ~1e-9 px for the mild lenses of HMD cameras.
inline Eigen::Vector2d undistortPixel(const CameraIntrinsics& intr, const Eigen::Vector2d& px, int iterations = 20) {
  const double fx = intr.K(0, 0), fy = intr.K(1, 1), cx = intr.K(0, 2), cy = intr.K(1, 2), s = intr.K(0, 1);
  const Eigen::Vector2d target((px.x() - cx - s * (px.y() - cy) / fy) / fx, (px.y() - cy) / fy);
  if (intr.distortion.isZero()) return px;
  Eigen::Vector2d n = target;
  for (int i = 0; i < iterations; ++i) n += target - distortNormalized(intr.distortion, n);
  return {fx * n.x() + s * n.y() + cx, fy * n.y() + cy};
}

}  // namespace imp::calibration
