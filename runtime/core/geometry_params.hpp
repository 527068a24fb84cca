#pragma once
// Geometry values in config files: 3-vectors and poses given as
// `position: [x, y, z]` + `rpy_deg: [roll, pitch, yaw]` (R = Rz * Ry * Rx).
#include <Eigen/Geometry>
#include <string_view>

#include "hal/param_tree.hpp"

namespace imp::config {

Result<Eigen::Vector3d> parseVector3(const ParamNode& node, std::string_view key);
Result<Eigen::Isometry3d> parsePose(const ParamNode& node);
// A box `{min: [x, y, z], max: [x, y, z]}` (a haptic device's workspace) into `min`/`max`;
// a missing or null node keeps the defaults they hold. Every component of max must be
// greater than min's.
Status parseBox(const ParamNode* node, Eigen::Vector3d& min, Eigen::Vector3d& max);

// A box placed in a scene (the IBR proxy's, the simulated room's): `position` and
// `rpy_deg` as parsePose, and `size: [x, y, z]` in metres, every one > 0. The caller
// checks which other keys it allows beside them.
struct PlacedBox {
  Eigen::Isometry3d pose;
  Eigen::Vector3d size;
};
Result<PlacedBox> parsePlacedBox(const ParamNode& item);

}  // namespace imp::config
