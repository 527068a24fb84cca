#pragma once
// Ray casting (dissertation Fig. 4.6): the fingertip pixel is undistorted with the
// camera's intrinsics, back-projected through the current camera pose and
// intersected with the prototype's controls (product::hitControl); the nearest
// control hit is the one the participant points at - enabled, not yet activated.
#include <Eigen/Geometry>

#include "hal/stereo_camera.hpp"
#include "runtime/core/product/control_hit.hpp"
#include "runtime/core/product/prototype.hpp"

namespace imp::interaction {

using RayHit = product::ControlHit;

class RayCaster {
 public:
  RayCaster(const product::Prototype& model, const CameraIntrinsics& intrinsics)
      : model_(model), intrinsics_(intrinsics) {}
  // T_cam_prototype: prototype -> camera.
  RayHit cast(const Eigen::Vector2d& px, const Eigen::Isometry3d& T_cam_prototype) const;

 private:
  const product::Prototype& model_;
  CameraIntrinsics intrinsics_;
};

}  // namespace imp::interaction
