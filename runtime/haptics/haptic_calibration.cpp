#include "runtime/haptics/haptic_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "runtime/core/geometry_params.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp::haptics {
namespace {

Result<Eigen::Isometry3d> parseMatrix(const ParamNode& node) {
  if (!node.isList() || node.items().size() != 4) return node.error("expected 4 rows of 4 numbers");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    auto row = node.items()[r].asNumbers(4);
    if (!row) return std::unexpected(row.error());
    for (int c = 0; c < 4; ++c) m(r, c) = (*row)[c];
  }
  if (!m.allFinite()) return node.error("every element must be finite");
  if (!m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9)) return node.error("the last row must be [0, 0, 0, 1]");
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-4) || R.determinant() < 0)
    return node.error("the 3x3 part is not a rotation (a calibration that is not rigid is written as its nearest rigid transform)");
  // Orthonormalised: what rounding in the file left must not skew forces.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

Result<Eigen::Isometry3d> parseTransform(const ParamNode& node) {
  if (!node.isMap()) return node.error("expected {position, rpy_deg} or {matrix}");
  if (node.has("matrix")) {
    if (auto s = node.checkKeys({"matrix"}); !s) return std::unexpected(s.error());
    return parseMatrix(*node.find("matrix"));
  }
  if (auto s = node.checkKeys({"position", "rpy_deg"}); !s) return std::unexpected(s.error());
  return config::parsePose(node);
}

}  // namespace

Result<HapticCalibration> parseHapticCalibration(const ParamNode& root) {
  if (!root.isMap()) return root.error("expected a map {T_board_base, method, rms_mm, points}");
  if (auto s = root.checkKeys({"T_board_base", "method", "rms_mm", "points"}); !s) return std::unexpected(s.error());
  HapticCalibration c;
  c.file = root.file();
  auto node = root.at("T_board_base");
  if (!node) return std::unexpected(node.error());
  auto T = parseTransform(**node);
  if (!T) return std::unexpected(T.error());
  c.T_board_base = *T;
  auto method = root.getOr<std::string>("method", c.method);
  if (!method) return std::unexpected(method.error());
  c.method = *method;
  if (root.has("rms_mm")) {
    auto rms = root.get<double>("rms_mm");
    if (!rms) return std::unexpected(rms.error());
    if (!(*rms >= 0)) return root.find("rms_mm")->error("must be >= 0");
    c.rmsMm = *rms;
  }
  if (root.has("points")) {
    auto points = root.get<int>("points");
    if (!points) return std::unexpected(points.error());
    if (*points < 0) return root.find("points")->error("must be >= 0");
    c.points = *points;
  }
  return c;
}

Result<HapticCalibration> loadHapticCalibration(const std::string& path) {
  auto root = config::loadYaml(path);
  if (!root) return std::unexpected(root.error());
  return parseHapticCalibration(*root);
}

std::string formatHapticCalibration(const HapticCalibration& c) {
  // rpy as parsePose reads it: R = Rz(yaw) * Ry(pitch) * Rx(roll).
  const Eigen::Matrix3d R = c.T_board_base.linear();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  double roll = std::atan2(R(2, 1), R(2, 2)), yaw = std::atan2(R(1, 0), R(0, 0));
  if (std::abs(R(2, 0)) > 1 - 1e-12) roll = 0, yaw = std::atan2(-R(0, 1), R(1, 1));  // pitch +-90: only yaw -+ roll is defined
  const double deg = 180.0 / std::numbers::pi;
  const Eigen::Vector3d p = c.T_board_base.translation();
  char text[512];
  std::snprintf(text, sizeof text,
                "# T_board_base of the haptic device: its base frame in the board (desk) frame.\n"
                "T_board_base: {position: [%.6f, %.6f, %.6f], rpy_deg: [%.6f, %.6f, %.6f]}\n"
                "method: %s\n",
                p.x(), p.y(), p.z(), roll * deg, pitch * deg, yaw * deg, c.method.c_str());
  std::string out = text;
  if (c.rmsMm) out += "rms_mm: " + std::to_string(*c.rmsMm) + "\n";
  if (c.points) out += "points: " + std::to_string(*c.points) + "\n";
  return out;
}

}  // namespace imp::haptics
