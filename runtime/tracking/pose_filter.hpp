#pragma once
// A one-euro filter on the tracked pose (Casiez et al. 2012), against the jitter
// of marker tracking that dissertation §2.1.2 complains about: strong smoothing
// while the head is still, little lag when it moves. Off by default.
#include <Eigen/Geometry>

#include "hal/clock.hpp"

namespace imp::tracking {

struct PoseFilterSettings {
  bool enabled = false;
  double minCutoffHz = 1.0;  // smoothing at rest
  double beta = 0.5;         // how fast the cutoff rises with speed (per m/s or rad/s)
  double derivativeCutoffHz = 1.0;
};

class PoseFilter {
 public:
  explicit PoseFilter(PoseFilterSettings s = {}) : s_(s) {}
  // Filters `pose` observed at `t`; a jump after a gap (> 0.5 s) restarts the filter.
  Eigen::Isometry3d filter(const Eigen::Isometry3d& pose, TimestampNs t);
  void reset() { started_ = false; }

 private:
  static double alpha(double cutoffHz, double dt);
  PoseFilterSettings s_;
  bool started_ = false;
  TimestampNs last_ = 0;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero(), velocity_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation_ = Eigen::Quaterniond::Identity();
  double angularSpeed_ = 0;
};

}  // namespace imp::tracking
