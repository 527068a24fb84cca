#pragma once
// The haptic loop's bodies as the compositor draws them (dissertation §6.7): the virtual
// tool - its glTF body, or its collision shapes - and each virtual object, as meshes made
// once; and every frame their poses in both eyes, from the latest HapticFrame and the
// tracked board pose, with the same camera pose math the product is drawn with. The real
// objects' counterparts are not drawn: the camera shows the real ones.
#include <array>
#include <span>
#include <vector>

#include "runtime/haptics/haptic_frame.hpp"
#include "runtime/haptics/scene.hpp"
#include "runtime/render/compositor.hpp"

namespace imp::pipeline {

class HapticBodies {
 public:
  // The tool first (body 0), then the scene's objects in their order. A glTF tool body
  // that cannot be read is an error naming it; one inside the binary's embedded config
  // (no file on disk) is drawn from the shapes instead.
  static Result<std::vector<render::Mesh>> meshes(const haptics::Scene& scene);

  // This frame's poses: the tool and objects at T_cam_board * T_board_body per eye.
  void update(const haptics::HapticFrame& frame, const Eigen::Isometry3d& T_camL_board,
              const Eigen::Isometry3d& T_camR_camL);
  std::span<const render::BodyPose> eye(int e) const {
    return {poses_[static_cast<std::size_t>(e)].data(), static_cast<std::size_t>(count_)};
  }

 private:
  std::array<std::array<render::BodyPose, 1 + haptics::kMaxVirtualObjects>, 2> poses_{};
  int count_ = 0;
};

}  // namespace imp::pipeline
