#pragma once
// Where the haptic device stands in the world: T_board_base, the device's base frame
// in the board (desk) frame (dissertation §6.3.2). A YAML file that the run config
// names (`haptics.calibration`) and that `imp calibrate haptic` writes:
//
//   T_board_base: {position: [x, y, z], rpy_deg: [roll, pitch, yaw]}   # R = Rz*Ry*Rx
//   # or T_board_base: {matrix: [[r00, r01, r02, tx], [...], [...], [0, 0, 0, 1]]}
//   method: manual          # how it was found (manual, rigid, similarity, affine), optional
//   rms_mm: 0.8             # the fit's residual, optional
//   points: 12              # the points it was fitted to, optional
//
// The transform must be rigid (forces are turned by its rotation): a fit that is not
// is written as its nearest rigid transform.
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "hal/param_tree.hpp"

namespace imp::haptics {

struct HapticCalibration {
  Eigen::Isometry3d T_board_base = Eigen::Isometry3d::Identity();
  std::string method = "manual";
  std::optional<double> rmsMm;
  std::optional<int> points;
  std::string file;  // where it was read from
};

Result<HapticCalibration> parseHapticCalibration(const ParamNode& root);
Result<HapticCalibration> loadHapticCalibration(const std::string& path);
// The file's text, in the form parseHapticCalibration reads (position + rpy_deg).
std::string formatHapticCalibration(const HapticCalibration& calibration);

}  // namespace imp::haptics
