#pragma once
// Where the camera -> prototype pose of a frame comes from. Marker tracking (the
// tracking issue) will implement this; until it lands the simulated rig's ground
// truth stands in, behind the same interface, so the interaction code will not change.
#include <Eigen/Geometry>
#include <optional>

#include "hal/ground_truth.hpp"
#include "hal/stereo_camera.hpp"

namespace imp::interaction {

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  // T_cam_prototype (prototype -> camera `eye`, 0 = left, 1 = right), or nothing
  // when the prototype is not tracked in this frame.
  virtual std::optional<Eigen::Isometry3d> cameraFromPrototype(const StereoFrame& frame, int eye) = 0;
};

// The sim's FrameTruth pose; real frames carry no truth, so it answers nothing there.
class TruthPoseSource final : public PoseSource {
 public:
  std::optional<Eigen::Isometry3d> cameraFromPrototype(const StereoFrame& frame, int eye) override {
    if (frame.truth == nullptr) return std::nullopt;
    return eye == 0 ? frame.truth->left.T_cam_prototype : frame.truth->right.T_cam_prototype;
  }
};

}  // namespace imp::interaction
