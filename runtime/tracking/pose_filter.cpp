#include "runtime/tracking/pose_filter.hpp"

#include <cmath>

namespace imp::tracking {

double PoseFilter::alpha(double cutoffHz, double dt) {
  const double tau = 1.0 / (2 * M_PI * cutoffHz);
  return 1.0 / (1.0 + tau / dt);
}

Eigen::Isometry3d PoseFilter::filter(const Eigen::Isometry3d& pose, TimestampNs t) {
  const double dt = nsToSeconds(t - last_);
  const Eigen::Quaterniond q(pose.linear());
  if (!s_.enabled) return pose;
  if (!started_ || dt <= 0 || dt > 0.5) {
    started_ = true;
    last_ = t;
    position_ = pose.translation();
    rotation_ = q;
    velocity_.setZero();
    angularSpeed_ = 0;
    return pose;
  }
  last_ = t;
  // Translation: filtered speed sets the cutoff, the cutoff sets the smoothing.
  const Eigen::Vector3d rawVelocity = (pose.translation() - position_) / dt;
  velocity_ += alpha(s_.derivativeCutoffHz, dt) * (rawVelocity - velocity_);
  position_ += alpha(s_.minCutoffHz + s_.beta * velocity_.norm(), dt) * (pose.translation() - position_);
  // Rotation: the same on the angle to the new orientation, by slerp.
  const Eigen::Quaterniond target = rotation_.dot(q) < 0 ? Eigen::Quaterniond(-q.coeffs()) : q;
  const double angle = rotation_.angularDistance(target);
  angularSpeed_ += alpha(s_.derivativeCutoffHz, dt) * (angle / dt - angularSpeed_);
  rotation_ = rotation_.slerp(alpha(s_.minCutoffHz + s_.beta * angularSpeed_, dt), target).normalized();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = rotation_.toRotationMatrix();
  out.translation() = position_;
  return out;
}

}  // namespace imp::tracking
