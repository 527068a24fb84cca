#include "runtime/ibr/capture_selector.hpp"

#include <cmath>
#include <numbers>

namespace imp::ibr {

CaptureSelector::Viewpoint CaptureSelector::viewpointOf(const Eigen::Isometry3d& T_cam_board) {
  const Eigen::Isometry3d T_board_cam = T_cam_board.inverse();
  return {T_board_cam.translation(), T_board_cam.linear().col(2)};
}

bool CaptureSelector::addsViewpoint(const Eigen::Isometry3d& T_cam_board) const {
  if (full()) return false;
  const Viewpoint v = viewpointOf(T_cam_board);
  const double cosTurn = std::cos(settings_.minTurnDeg * std::numbers::pi / 180.0);
  for (const Viewpoint& k : kept_) {
    const bool near = (k.centre - v.centre).norm() < settings_.minMoveM;
    const bool sameWay = k.direction.dot(v.direction) > cosTurn;
    if (near && sameWay) return false;  // this viewpoint is sampled already
  }
  return true;
}

void CaptureSelector::keep(const Eigen::Isometry3d& T_cam_board) { kept_.push_back(viewpointOf(T_cam_board)); }

}  // namespace imp::ibr
