#include "runtime/haptics/calibration_fit.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

namespace imp::haptics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void scoreFit(const std::vector<PointPair>& pairs, FitResult& fit) {
  double sum = 0;
  fit.residualMm.clear();
  fit.maxMm = 0;
  for (const PointPair& p : pairs) {
    const double mm = (fit.T_board_base * p.base - p.board).norm() * 1e3;
    fit.residualMm.push_back(mm);
    sum += mm * mm;
    fit.maxMm = std::max(fit.maxMm, mm);
  }
  fit.rmsMm = std::sqrt(sum / static_cast<double>(pairs.size()));
}

// Rows: each pair's offset from the pairs' centroid.
Eigen::MatrixXd centred(const std::vector<PointPair>& pairs, bool board, Eigen::Vector3d& centroid) {
  centroid.setZero();
  for (const PointPair& p : pairs) centroid += board ? p.board : p.base;
  centroid /= static_cast<double>(pairs.size());
  Eigen::MatrixXd m(pairs.size(), 3);
  for (std::size_t i = 0; i < pairs.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = ((board ? pairs[i].board : pairs[i].base) - centroid).transpose();
  return m;
}

// Umeyama 1991: the rotation (and with `withScale` the scale) that best maps the
// centred base points onto the centred board points. Its conditioning is that of the
// cross-covariance's two largest singular values: the rotation is determined when the
// points span a plane, whatever the third.
FitResult umeyama(const std::vector<PointPair>& pairs, bool withScale) {
  Eigen::Vector3d muBase, muBoard;
  const Eigen::MatrixXd X = centred(pairs, false, muBase), Y = centred(pairs, true, muBoard);
  const Eigen::Matrix3d sigma = Y.transpose() * X / static_cast<double>(pairs.size());
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s.z() = -1;  // a rotation, not a reflection
  const Eigen::Matrix3d R = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  const double varianceBase = X.squaredNorm() / static_cast<double>(pairs.size());
  FitResult fit;
  fit.method = withScale ? "similarity" : "rigid";
  fit.scale = withScale ? svd.singularValues().dot(s) / varianceBase : 1.0;
  fit.T_board_base.linear() = fit.scale * R;
  fit.T_board_base.translation() = muBoard - fit.scale * R * muBase;
  const Eigen::Vector3d d = svd.singularValues();
  fit.condition = d(1) > 1e-12 * d(0) ? d(0) / d(1) : kInf;
  scoreFit(pairs, fit);
  return fit;
}

// The seed's affine transform: 12 unknowns by linear least squares. Its conditioning
// is that of the centred base points: coplanar points leave one column free (inf).
FitResult affine(const std::vector<PointPair>& pairs) {
  const auto n = static_cast<Eigen::Index>(pairs.size());
  Eigen::MatrixXd A(n, 4), B(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    A.row(i) << pairs[static_cast<std::size_t>(i)].base.transpose(), 1.0;
    B.row(i) = pairs[static_cast<std::size_t>(i)].board.transpose();
  }
  Eigen::Vector3d mu;
  const Eigen::JacobiSVD<Eigen::MatrixXd> spread(centred(pairs, false, mu));
  const Eigen::Vector3d sv = spread.singularValues();
  FitResult fit;
  fit.method = "affine";
  fit.condition = sv(2) > 1e-9 * sv(0) ? sv(0) / sv(2) : kInf;
  // Least squares with the minimum norm where the points leave it undetermined.
  const Eigen::MatrixXd M = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(B);  // 4 x 3
  fit.T_board_base.matrix().topRows<3>() = M.transpose();
  scoreFit(pairs, fit);
  return fit;
}

}  // namespace

Eigen::Isometry3d nearestRigid(const Eigen::Affine3d& T) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(T.linear(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s.z() = -1;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  out.translation() = T.translation();
  return out;
}

Result<CalibrationFits> fitCalibration(const std::vector<PointPair>& pairs) {
  if (pairs.size() < 3)
    return fail(ErrorCode::InvalidArgument, "haptic calibration: " + std::to_string(pairs.size()) +
                                                " points sampled; at least 3 (not on one line) are needed");
  for (const PointPair& p : pairs)
    if (!p.base.allFinite() || !p.board.allFinite())
      return fail(ErrorCode::InvalidArgument, "haptic calibration: a sampled point is not finite");
  CalibrationFits f;
  f.rigid = umeyama(pairs, false);
  if (!std::isfinite(f.rigid.condition))
    return fail(ErrorCode::InvalidArgument, "haptic calibration: the sampled points lie on one line; "
                                            "sample corners that span the board");
  f.similarity = umeyama(pairs, true);
  f.affine = affine(pairs);
  const bool useAffine = f.affine.condition <= kMaxAffineCondition && f.affine.condition < f.rigid.condition;
  f.chosen = useAffine ? "affine" : "rigid";
  f.T_board_base = useAffine ? nearestRigid(f.affine.T_board_base) : nearestRigid(f.rigid.T_board_base);
  return f;
}

}  // namespace imp::haptics
