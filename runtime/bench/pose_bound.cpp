#include "runtime/bench/pose_bound.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace imp::bench {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The pose moved by (rotation vector, translation), the rotation applied on the left.
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T, const Vector6d& d) {
  Eigen::Isometry3d out = T;
  const Eigen::Vector3d w = d.head<3>();
  if (w.norm() > 0) out.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * T.linear();
  out.translation() += d.tail<3>();
  return out;
}

Eigen::Vector2d pixel(const tracking::ViewModel& v, const Eigen::Isometry3d& T_left_marker, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = v.K * (v.T_view_left * (T_left_marker * p));
  return q.head<2>() / q.z();
}

}  // namespace

Eigen::Matrix3d translationCovariance(std::span<const tracking::ViewModel> views, std::span<const Eigen::Vector3d> points,
                                      const Eigen::Isometry3d& T_left_marker, double pixelVariance) {
  constexpr double kStep = 1e-7;  // radians / metres: central differences
  Matrix6d information = Matrix6d::Zero();
  for (const tracking::ViewModel& v : views)
    for (const Eigen::Vector3d& p : points) {
      Eigen::Matrix<double, 2, 6> J;
      for (int k = 0; k < 6; ++k) {
        Vector6d d = Vector6d::Zero();
        d[k] = kStep;
        J.col(k) = (pixel(v, perturbed(T_left_marker, d), p) - pixel(v, perturbed(T_left_marker, -d), p)) / (2 * kStep);
      }
      information += J.transpose() * J;
    }
  const Matrix6d covariance = pixelVariance * information.inverse();
  return covariance.bottomRightCorner<3, 3>();
}

double meanErrorLength(const Eigen::Matrix3d& cov, std::mt19937_64& rng, int samples) {
  const Eigen::Matrix3d L = cov.llt().matrixL();
  std::normal_distribution<double> n;
  double sum = 0;
  for (int i = 0; i < samples; ++i) sum += (L * Eigen::Vector3d(n(rng), n(rng), n(rng))).norm();
  return sum / samples;
}

}  // namespace imp::bench
