#include "runtime/interaction/ray_caster.hpp"

#include "runtime/core/lens_model.hpp"

namespace imp::interaction {

RayHit RayCaster::cast(const Eigen::Vector2d& px, const Eigen::Isometry3d& T_cam_prototype) const {
  const Eigen::Vector2d n = calibration::undistortNormalized(intrinsics_, px);
  const Eigen::Isometry3d T_proto_cam = T_cam_prototype.inverse();
  // A unit direction, so that the hit's distance is in metres.
  const Eigen::Vector3d dir = (T_proto_cam.linear() * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
  return product::hitControl(model_.controls, T_proto_cam.translation(), dir);
}

}  // namespace imp::interaction
