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

Status parseBox(const ParamNode* node, Eigen::Vector3d& min, Eigen::Vector3d& max) {
  if (node == nullptr || node->isNull()) return {};
  if (!node->isMap()) return node->error("expected a map {min: [x, y, z], max: [x, y, z]}");
  if (auto s = node->checkKeys({"min", "max"}); !s) return s;
  auto lo = parseVector3(*node, "min");
  if (!lo) return std::unexpected(lo.error());
  auto hi = parseVector3(*node, "max");
  if (!hi) return std::unexpected(hi.error());
  if (!(lo->array() < hi->array()).all()) return node->find("max")->error("every component must be greater than in workspace.min");
  min = *lo, max = *hi;
  return {};
}

Result<PlacedBox> parsePlacedBox(const ParamNode& item) {
  auto pose = parsePose(item);
  if (!pose) return std::unexpected(pose.error());
  auto size = parseVector3(item, "size");
  if (!size) return std::unexpected(size.error());
  if ((size->array() <= 0).any()) return item.at("size").value()->error("every size must be > 0");
  return PlacedBox{*pose, *size};
}

}  // namespace imp::config
