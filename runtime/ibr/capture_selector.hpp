#pragma once
// Which tracked frames of a scene capture become dataset images (dissertation §6.3.1):
// the dataset samples the plenoptic function over the region the participant will look
// from, so a frame is kept only where it adds a viewpoint - its camera is at least
// min_move_m from every kept one, or looks at least min_turn_deg away from each of the
// kept ones near it - and only when its pose was tracked well enough to trust.
#include <Eigen/Geometry>
#include <vector>

#include "runtime/ibr/ibr_config.hpp"

namespace imp::ibr {

class CaptureSelector {
 public:
  explicit CaptureSelector(const CaptureSettings& settings) : settings_(settings) {}

  // Whether a view from T_cam_board adds a viewpoint to the kept ones.
  bool addsViewpoint(const Eigen::Isometry3d& T_cam_board) const;
  void keep(const Eigen::Isometry3d& T_cam_board);
  bool full() const { return static_cast<int>(kept_.size()) >= settings_.maxImages; }
  std::size_t count() const { return kept_.size(); }

 private:
  struct Viewpoint {
    Eigen::Vector3d centre, direction;  // board frame
  };
  static Viewpoint viewpointOf(const Eigen::Isometry3d& T_cam_board);

  CaptureSettings settings_;
  std::vector<Viewpoint> kept_;
};

}  // namespace imp::ibr
