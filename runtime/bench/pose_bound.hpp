#pragma once
// What any least-squares pose can do with given corners: the first-order covariance
// sigma^2 (J^T J)^-1 of the pose from the corners' projections (J: pixels by the six
// pose parameters, at the true pose). By Gauss-Markov no linear unbiased estimator
// beats it, whatever the noise's shape, so the tracking bench measures its LM against
// it: the mono/stereo gain the geometry allows is the ratio of these bounds.
#include <Eigen/Geometry>
#include <random>
#include <span>

#include "runtime/tracking/pose_estimator.hpp"

namespace imp::bench {

// Covariance of the translation (metres^2) of T_left_marker, from `points` (marker
// frame) seen in every view of `views`, each pixel coordinate with noise variance
// `pixelVariance`.
Eigen::Matrix3d translationCovariance(std::span<const tracking::ViewModel> views, std::span<const Eigen::Vector3d> points,
                                      const Eigen::Isometry3d& T_left_marker, double pixelVariance);

// The mean length of a zero-mean Gaussian error with covariance `cov`, by sampling
// (the benches report mean errors, and a depth-dominated error's mean is not its RMS).
double meanErrorLength(const Eigen::Matrix3d& cov, std::mt19937_64& rng, int samples = 256);

}  // namespace imp::bench
