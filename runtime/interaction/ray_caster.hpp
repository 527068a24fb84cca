#pragma once
// Ray casting (dissertation Fig. 4.6): the fingertip pixel is undistorted with the
// camera's intrinsics, back-projected through the current camera pose and
// intersected with the prototype's controls; the nearest control hit is the one
// the participant points at - enabled, not yet activated.
#include <Eigen/Geometry>
#include <optional>

#include "hal/stereo_camera.hpp"
#include "runtime/interaction/prototype_model.hpp"

namespace imp::interaction {

// Distorted pixel -> normalised image coordinates (x/z, y/z), inverting OpenCV's
// k1 k2 p1 p2 k3 model by fixed-point iteration as cv::undistortPoints does.
Eigen::Vector2d undistortPixel(const CameraIntrinsics& intrinsics, const Eigen::Vector2d& px);
// The forward model, for tests and for drawing: camera-frame point -> distorted pixel.
Eigen::Vector2d projectPoint(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& pCam);

struct RayHit {
  const Control* control = nullptr;  // null: the ray misses every control
  Eigen::Vector3d pointPrototype = Eigen::Vector3d::Zero();
  double distanceM = 0;
};

class RayCaster {
 public:
  RayCaster(const PrototypeModel& model, const CameraIntrinsics& intrinsics) : model_(model), intrinsics_(intrinsics) {}
  // T_cam_prototype: prototype -> camera.
  RayHit cast(const Eigen::Vector2d& px, const Eigen::Isometry3d& T_cam_prototype) const;

 private:
  const PrototypeModel& model_;
  CameraIntrinsics intrinsics_;
};

}  // namespace imp::interaction
