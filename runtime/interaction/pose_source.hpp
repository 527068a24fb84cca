#pragma once
// Where the camera -> prototype pose of a frame comes from: the marker tracker in the
// runtime (pipeline/tracked_pose_source.hpp); tests may stand in a known pose.
#include <Eigen/Geometry>
#include <optional>

#include "hal/stereo_camera.hpp"

namespace imp::interaction {

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  // T_cam_prototype (prototype -> camera `eye`, 0 = left, 1 = right), or nothing
  // when the prototype is not tracked in this frame.
  virtual std::optional<Eigen::Isometry3d> cameraFromPrototype(const StereoFrame& frame, int eye) = 0;
};

}  // namespace imp::interaction
