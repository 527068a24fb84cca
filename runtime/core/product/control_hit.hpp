#pragma once
// The one ray-control hit test (dissertation Fig. 4.6): a ray in the prototype frame
// against every control's plane and outline; the nearest control hit in front of the
// ray's origin wins. The fingertip ray (interaction) and the simulator's scripted
// participant both ask here.
#include <Eigen/Core>
#include <vector>

#include "runtime/core/product/prototype.hpp"

namespace imp::product {

struct ControlHit {
  const Control* control = nullptr;  // null: the ray misses every control
  Eigen::Vector3d pointPrototype = Eigen::Vector3d::Zero();
  double distanceM = 0;  // along the ray, in units of |direction| (0 on a miss)
};

// `origin` and `direction` in the prototype frame; `direction` need not be unit length.
ControlHit hitControl(const std::vector<Control>& controls, const Eigen::Vector3d& origin,
                      const Eigen::Vector3d& direction);

}  // namespace imp::product
