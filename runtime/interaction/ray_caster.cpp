#include "runtime/interaction/ray_caster.hpp"

#include <limits>

namespace imp::interaction {

Eigen::Vector2d undistortPixel(const CameraIntrinsics& c, const Eigen::Vector2d& px) {
  const double fx = c.K(0, 0), fy = c.K(1, 1), cx = c.K(0, 2), cy = c.K(1, 2), skew = c.K(0, 1);
  const double y0 = (px.y() - cy) / fy;
  const double x0 = (px.x() - cx - skew * y0) / fx;
  const double k1 = c.distortion[0], k2 = c.distortion[1], p1 = c.distortion[2], p2 = c.distortion[3],
               k3 = c.distortion[4];
  double x = x0, y = y0;
  for (int i = 0; i < 20; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1 + ((k3 * r2 + k2) * r2 + k1) * r2;
    const double dx = 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double dy = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    x = (x0 - dx) / radial;
    y = (y0 - dy) / radial;
  }
  return {x, y};
}

Eigen::Vector2d projectPoint(const CameraIntrinsics& c, const Eigen::Vector3d& p) {
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double k1 = c.distortion[0], k2 = c.distortion[1], p1 = c.distortion[2], p2 = c.distortion[3],
               k3 = c.distortion[4];
  const double r2 = x * x + y * y;
  const double radial = 1 + ((k3 * r2 + k2) * r2 + k1) * r2;
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return {c.K(0, 0) * xd + c.K(0, 1) * yd + c.K(0, 2), c.K(1, 1) * yd + c.K(1, 2)};
}

RayHit RayCaster::cast(const Eigen::Vector2d& px, const Eigen::Isometry3d& T_cam_prototype) const {
  const Eigen::Vector2d n = undistortPixel(intrinsics_, px);
  const Eigen::Isometry3d T_proto_cam = T_cam_prototype.inverse();
  const Eigen::Vector3d origin = T_proto_cam.translation();
  const Eigen::Vector3d dir = (T_proto_cam.linear() * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
  RayHit best;
  best.distanceM = std::numeric_limits<double>::infinity();
  for (const Control& c : model_.controls) {
    const double facing = dir.dot(c.normal);
    if (std::abs(facing) < 1e-12) continue;  // the ray runs along the control's plane
    const double s = (c.center - origin).dot(c.normal) / facing;
    if (s <= 0 || s >= best.distanceM) continue;  // behind the camera, or behind a nearer hit
    const Eigen::Vector3d hit = origin + s * dir;
    const Eigen::Vector3d local = hit - c.center;
    if (!c.contains({local.dot(c.u), local.dot(c.v)})) continue;
    best = RayHit{&c, hit, s};
  }
  if (best.control == nullptr) best.distanceM = 0;
  return best;
}

}  // namespace imp::interaction
