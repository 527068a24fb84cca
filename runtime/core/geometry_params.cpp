#include "runtime/core/geometry_params.hpp"

#include <numbers>

namespace imp::config {

Result<Eigen::Vector3d> parseVector3(const ParamNode& node, std::string_view key) {
  auto child = node.at(key);
  if (!child) return std::unexpected(child.error());
  auto v = (*child)->asNumbers(3);
  if (!v) return std::unexpected(v.error());
  return Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
}

Result<Eigen::Isometry3d> parsePose(const ParamNode& node) {
  auto position = parseVector3(node, "position");
  if (!position) return std::unexpected(position.error());
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (node.has("rpy_deg")) {
    auto r = parseVector3(node, "rpy_deg");
    if (!r) return std::unexpected(r.error());
    rpy = *r * (std::numbers::pi / 180.0);
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = *position;
  return pose;
}

}  // namespace imp::config
