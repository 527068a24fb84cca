#pragma once
// OpenCV's 5-coefficient lens model (k1 k2 p1 p2 k3) on hal's CameraIntrinsics:
// projection of camera-frame points to distorted pixels, and its inverse for
// detected pixels. The one copy of the model: tracking, the fingertip ray, the
// overlay and the simulated camera all project through here (the shaders through
// gl_lens.hpp's GLSL copy of projectDistorted).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "hal/stereo_camera.hpp"

namespace imp::calibration {

inline Eigen::Vector2d distortNormalized(const Eigen::Matrix<double, 5, 1>& d, const Eigen::Vector2d& n) {
  const double x = n.x(), y = n.y(), r2 = x * x + y * y;
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  return {x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x),
          y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y};
}

// Camera-frame point -> distorted pixel.
inline Eigen::Vector2d projectDistorted(const CameraIntrinsics& intr, const Eigen::Vector3d& p) {
  const Eigen::Vector2d d = distortNormalized(intr.distortion, p.head<2>() / p.z());
  return {intr.K(0, 0) * d.x() + intr.K(0, 1) * d.y() + intr.K(0, 2), intr.K(1, 1) * d.y() + intr.K(1, 2)};
}

// Distorted pixel -> normalised image coordinates (x/z, y/z) of its ray, by the
// fixed-point iteration of cv::undistortPoints; exact to ~1e-9 px for the mild lenses
// of HMD cameras.
inline Eigen::Vector2d undistortNormalized(const CameraIntrinsics& intr, const Eigen::Vector2d& px,
                                           int iterations = 20) {
  const double fx = intr.K(0, 0), fy = intr.K(1, 1), cx = intr.K(0, 2), cy = intr.K(1, 2), s = intr.K(0, 1);
  const double y0 = (px.y() - cy) / fy;
  const double x0 = (px.x() - cx - s * y0) / fx;
  const auto& d = intr.distortion;
  double x = x0, y = y0;
  if (d.isZero()) return {x, y};
  for (int i = 0; i < iterations; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1 + ((d[4] * r2 + d[1]) * r2 + d[0]) * r2;
    const double dx = 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
    const double dy = d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
    x = (x0 - dx) / radial;
    y = (y0 - dy) / radial;
  }
  return {x, y};
}

// r^2 (normalised) beyond which the polynomial is no longer the lens and may fold back:
// twice that of the image corner furthest from the principal point, undistorted.
inline double maxRadiusSquared(const CameraIntrinsics& intr) {
  const double fx = intr.K(0, 0), fy = intr.K(1, 1), cx = intr.K(0, 2), cy = intr.K(1, 2);
  double r2 = 0;
  for (double x : {0.0, static_cast<double>(intr.width)})
    for (double y : {0.0, static_cast<double>(intr.height)})
      r2 = std::max(r2, std::pow((x - cx) / fx, 2) + std::pow((y - cy) / fy, 2));
  return r2 * 2.0;
}

// The ideal pinhole pixel (same K) that a detected, distorted pixel's ray would hit
// without the lens.
inline Eigen::Vector2d undistortPixel(const CameraIntrinsics& intr, const Eigen::Vector2d& px, int iterations = 20) {
  if (intr.distortion.isZero()) return px;
  const Eigen::Vector2d n = undistortNormalized(intr, px, iterations);
  return {intr.K(0, 0) * n.x() + intr.K(0, 1) * n.y() + intr.K(0, 2), intr.K(1, 1) * n.y() + intr.K(1, 2)};
}

}  // namespace imp::calibration
