#pragma once
// The least-squares fits of the haptic calibration (dissertation §6.3.2): point pairs
// (the stylus tip in the device's base frame, the same point in the board frame) give
// T_board_base. The seed fits an affine transform; we also fit a similarity and a
// rigid transform (Umeyama 1991), report all three with their residuals, and use the
// better-conditioned of affine and rigid/similarity. Board corners all lie in the desk
// plane, which leaves the affine fit's out-of-plane column undetermined: there the
// rigid fit is the one to trust, and the condition numbers say so.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::haptics {

struct PointPair {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();   // the tip as the device measured it
  Eigen::Vector3d board = Eigen::Vector3d::Zero();  // where the point is on the board
};

struct FitResult {
  std::string method;                    // "affine", "similarity" or "rigid"
  Eigen::Affine3d T_board_base = Eigen::Affine3d::Identity();  // as fitted (affine: not rigid)
  double scale = 1;                      // similarity: the fitted scale; else 1
  double condition = 0;                  // of what the fit solved: large = ill-posed (inf: singular)
  double rmsMm = 0, maxMm = 0;
  std::vector<double> residualMm;        // per pair, |T * base - board|
};

struct CalibrationFits {
  FitResult affine, similarity, rigid;
  // Which one T_board_base comes from: the better-conditioned of affine and rigid
  // (a similarity's scale cannot be written into a rigid calibration file).
  std::string chosen;
  Eigen::Isometry3d T_board_base = Eigen::Isometry3d::Identity();  // rigid, always
};

// The affine condition number beyond which the affine fit is not used.
inline constexpr double kMaxAffineCondition = 1e4;

// Needs at least 3 pairs not on one line (4 not in one plane for the affine fit to be
// determined; with fewer, it is reported as singular and not chosen).
Result<CalibrationFits> fitCalibration(const std::vector<PointPair>& pairs);

// The rigid transform nearest to an affine one (the polar decomposition's rotation).
Eigen::Isometry3d nearestRigid(const Eigen::Affine3d& T);

}  // namespace imp::haptics
