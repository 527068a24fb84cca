#pragma once
// Scripted motion from keyframes: points (the fingertip) and camera poses (the
// head, given as position + look-at point), interpolated linearly in time and
// held constant before the first and after the last keyframe.
#include <Eigen/Geometry>
#include <vector>

#include "hal/param_tree.hpp"
#include "runtime/core/geometry_params.hpp"

namespace imp::sim {

class PointTrajectory {
 public:
  struct Key {
    double t;
    Eigen::Vector3d position;
  };
  static Result<PointTrajectory> parse(const ParamNode& keyframes);
  static PointTrajectory constant(const Eigen::Vector3d& p) { return PointTrajectory({{0.0, p}}); }
  explicit PointTrajectory(std::vector<Key> keys) : keys_(std::move(keys)) {}
  Eigen::Vector3d at(double t) const;
  double endTime() const { return keys_.back().t; }

 private:
  std::vector<Key> keys_;
};

// Camera pose: z forward (towards the look-at point), x right, y down (OpenCV).
class CameraTrajectory {
 public:
  CameraTrajectory()
      : positions_(PointTrajectory::constant({0.0, -0.4, 0.5})),
        targets_(PointTrajectory::constant({0.0, 0.0, 0.0})) {}
  static Result<CameraTrajectory> parse(const ParamNode& keyframes);
  Eigen::Isometry3d T_world_cam(double t) const;

 private:
  CameraTrajectory(PointTrajectory positions, PointTrajectory targets)
      : positions_(std::move(positions)), targets_(std::move(targets)) {}
  PointTrajectory positions_;
  PointTrajectory targets_;
};

// Camera pose looking from `eye` at `target` with world z up.
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

using config::parsePose;
using config::parseVector3;

}  // namespace imp::sim
