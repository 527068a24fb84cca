#pragma once
// The simulated scene's one light (board frame), Lambert plus ambient: the shade of a
// surface by its normal. The desk and the wall have theirs baked into their textures.
#include <Eigen/Core>
#include <algorithm>

namespace imp::sim {

inline double lambertShade(const Eigen::Vector3d& normalBoard) {
  static const Eigen::Vector3d kLightDir = Eigen::Vector3d(0.3, -0.4, 1.0).normalized();
  return 0.35 + 0.65 * std::max(0.0, normalBoard.normalized().dot(kLightDir));
}

}  // namespace imp::sim
