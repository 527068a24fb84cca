#pragma once
// The hand stage's camera->prototype pose from marker tracking: the tracked board
// pose of this frame times the prototype's pose on the board. While tracking is
// lost it answers nothing, so no press goes to a control under a stale pose.
#include "runtime/interaction/pose_source.hpp"
#include "runtime/tracking/stereo_tracker.hpp"

namespace imp::pipeline {

class TrackedPoseSource final : public interaction::PoseSource {
 public:
  TrackedPoseSource(const Eigen::Isometry3d& T_board_prototype, const Eigen::Isometry3d& T_camR_camL)
      : T_board_prototype_(T_board_prototype), T_camR_camL_(T_camR_camL) {}

  void update(const tracking::TrackingResult* result) { result_ = result; }

  std::optional<Eigen::Isometry3d> cameraFromPrototype(const StereoFrame&, int eye) override {
    if (result_ == nullptr || result_->lost) return std::nullopt;
    const Eigen::Isometry3d T_camL_prototype = result_->T_camL_board * T_board_prototype_;
    return eye == 0 ? T_camL_prototype : Eigen::Isometry3d(T_camR_camL_ * T_camL_prototype);
  }

 private:
  Eigen::Isometry3d T_board_prototype_, T_camR_camL_;
  const tracking::TrackingResult* result_ = nullptr;
};

}  // namespace imp::pipeline
