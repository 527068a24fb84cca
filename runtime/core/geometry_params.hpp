#pragma once
// Geometry values in config files: 3-vectors and poses given as
// `position: [x, y, z]` + `rpy_deg: [roll, pitch, yaw]` (R = Rz * Ry * Rx).
#include <Eigen/Geometry>
#include <string_view>

#include "hal/param_tree.hpp"

namespace imp::config {

Result<Eigen::Vector3d> parseVector3(const ParamNode& node, std::string_view key);
Result<Eigen::Isometry3d> parsePose(const ParamNode& node);

}  // namespace imp::config
