#pragma once
// For benchmarks and tests of the hand stage alone: the simulator's ground-truth pose
// as its pose source, so that segmentation and fingertip are scored free of tracking
// error. A harness, never a stage: the frame loop tracks the board.
#include "hal/ground_truth.hpp"
#include "runtime/interaction/pose_source.hpp"

namespace imp::bench {

class TruthPoseSource final : public interaction::PoseSource {
 public:
  std::optional<Eigen::Isometry3d> cameraFromPrototype(const StereoFrame& frame, int eye) override {
    if (frame.truth == nullptr) return std::nullopt;
    return eye == 0 ? frame.truth->left.T_cam_prototype : frame.truth->right.T_cam_prototype;
  }
};

}  // namespace imp::bench
