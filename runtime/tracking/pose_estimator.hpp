#pragma once
// Marker pose estimation after dissertation §3.1, on ideal (undistorted) pixels:
//  - mono linear (§3.1.1, eq. 3.9-3.13): plane homography H, [r1 r2 t] = A^-1 H,
//    renormalised rotation, translation by least squares over the points;
//  - multi-view linear (§3.1.2, eq. 3.14-3.22): one over-constrained N x 9 system
//    over every view and point of a planar target;
//  - Levenberg-Marquardt refinement of the rotation (as a Rodrigues/so(3) increment
//    on the current estimate) and translation over all views, with a Huber loss so
//    that one bad corner does not drag the pose.
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "hal/result.hpp"

namespace imp::tracking {

// One camera: ideal pinhole intrinsics and its pose relative to the left camera.
struct ViewModel {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Isometry3d T_view_left = Eigen::Isometry3d::Identity();
};

// A point of a planar target (its own frame, z = 0) seen in one view.
struct PlanarObservation {
  Eigen::Vector2d planePoint;
  Eigen::Vector2d pixel;  // ideal pixel
  int view = 0;
};

// A board point (board frame) seen in one view.
struct Observation {
  Eigen::Vector3d boardPoint;
  Eigen::Vector2d pixel;  // ideal pixel
  int view = 0;
};

// Pose of the plane in the camera frame of the view that saw `obs` (>= 4 points; their view index is ignored).
Result<Eigen::Isometry3d> solveMonoLinear(const Eigen::Matrix3d& K, std::span<const PlanarObservation> obs);

// Pose of the plane in the left camera frame from >= 4 points over >= 2 views.
Result<Eigen::Isometry3d> solveMultiViewLinear(std::span<const ViewModel> views,
                                               std::span<const PlanarObservation> obs);

struct LmSettings {
  int maxIterations = 500;  // rare far starts (mono, near the flip ambiguity) need a few hundred
  double huberPx = 4.0;  // residuals beyond this count linearly (0 = plain least squares)
};

struct LmResult {
  Eigen::Isometry3d T_left_board = Eigen::Isometry3d::Identity();
  double rmsPx = 0;        // root mean square reprojection error over all points
  double initialRmsPx = 0;
  double initialCost = 0, finalCost = 0;  // the robust (Huber) objective LM minimises
  int iterations = 0;
  bool converged = false;
};

LmResult refinePose(std::span<const ViewModel> views, std::span<const Observation> obs,
                    const Eigen::Isometry3d& initial, const LmSettings& settings = {});

// Root mean square reprojection error (pixels) of a pose; points behind a camera count as 1e6 px.
double reprojectionRms(std::span<const ViewModel> views, std::span<const Observation> obs,
                       const Eigen::Isometry3d& T_left_board);

}  // namespace imp::tracking
