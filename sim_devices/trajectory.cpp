#include "sim_devices/trajectory.hpp"

#include <cmath>

namespace imp::sim {

namespace {

Result<std::vector<PointTrajectory::Key>> parseKeys(const ParamNode& keyframes,
                                                    std::string_view positionKey) {
  if (!keyframes.isList() || keyframes.size() == 0)
    return keyframes.error("expected a non-empty list of keyframes");
  std::vector<PointTrajectory::Key> keys;
  for (const ParamNode& k : keyframes.items()) {
    auto t = k.get<double>("t");
    if (!t) return std::unexpected(t.error());
    if (!keys.empty() && *t <= keys.back().t)
      return k.error("keyframe times must increase (t = " + std::to_string(*t) + ")");
    auto p = parseVector3(k, positionKey);
    if (!p) return std::unexpected(p.error());
    keys.push_back({*t, *p});
  }
  return keys;
}

}  // namespace

Result<PointTrajectory> PointTrajectory::parse(const ParamNode& keyframes) {
  for (const ParamNode& k : keyframes.items())
    if (auto s = k.checkKeys({"t", "position"}); !s) return std::unexpected(s.error());
  auto keys = parseKeys(keyframes, "position");
  if (!keys) return std::unexpected(keys.error());
  return PointTrajectory(std::move(*keys));
}

Eigen::Vector3d PointTrajectory::at(double t) const {
  if (t <= keys_.front().t) return keys_.front().position;
  for (std::size_t i = 1; i < keys_.size(); ++i) {
    if (t <= keys_[i].t) {
      const double a = (t - keys_[i - 1].t) / (keys_[i].t - keys_[i - 1].t);
      return (1.0 - a) * keys_[i - 1].position + a * keys_[i].position;
    }
  }
  return keys_.back().position;
}

Result<CameraTrajectory> CameraTrajectory::parse(const ParamNode& keyframes) {
  for (const ParamNode& k : keyframes.items())
    if (auto s = k.checkKeys({"t", "position", "look_at"}); !s) return std::unexpected(s.error());
  auto positions = parseKeys(keyframes, "position");
  if (!positions) return std::unexpected(positions.error());
  auto targets = parseKeys(keyframes, "look_at");
  if (!targets) return std::unexpected(targets.error());
  for (std::size_t i = 0; i < positions->size(); ++i)
    if (((*positions)[i].position - (*targets)[i].position).norm() < 1e-6)
      return keyframes.items()[i].error("position and look_at coincide");
  return CameraTrajectory(PointTrajectory(std::move(*positions)),
                          PointTrajectory(std::move(*targets)));
}

Eigen::Isometry3d CameraTrajectory::T_world_cam(double t) const {
  return lookAt(positions_.at(t), targets_.at(t));
}

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (std::abs(z.dot(up)) > 0.999) up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = z.cross(up).normalized();  // right in the image
  const Eigen::Vector3d y = z.cross(x);                // down in the image
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

}  // namespace imp::sim
