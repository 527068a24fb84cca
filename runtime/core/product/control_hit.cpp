#include "runtime/core/product/control_hit.hpp"

#include <cmath>
#include <limits>

namespace imp::product {

ControlHit hitControl(const std::vector<Control>& controls, const Eigen::Vector3d& origin,
                      const Eigen::Vector3d& direction) {
  ControlHit best;
  best.distanceM = std::numeric_limits<double>::infinity();
  for (const Control& c : controls) {
    const double facing = direction.dot(c.normal);
    if (std::abs(facing) < 1e-12) continue;  // the ray runs along the control's plane
    const double s = (c.center - origin).dot(c.normal) / facing;
    if (!(s > 0) || s >= best.distanceM) continue;  // behind the origin, or behind a nearer hit
    const Eigen::Vector3d hit = origin + s * direction;
    const Eigen::Vector3d local = hit - c.center;
    if (!c.contains({local.dot(c.u), local.dot(c.v)})) continue;
    best = ControlHit{&c, hit, s};
  }
  if (best.control == nullptr) best.distanceM = 0;
  return best;
}

}  // namespace imp::product
