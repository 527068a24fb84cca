#include "runtime/tracking/pose_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <cmath>

namespace imp::tracking {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) *= -1;
    r = u * svd.matrixV().transpose();
  }
  return r;
}

// Eq. 3.13, then the nearest proper rotation (the LM update needs one).
Eigen::Matrix3d rotationFromColumns(const Eigen::Vector3d& r1, const Eigen::Vector3d& r2) {
  Eigen::Matrix3d r;
  r.col(0) = r1 / r1.norm();
  r.col(1) = r2 / r2.norm();
  r.col(2) = r1.cross(r2) / (r1.norm() * r2.norm());
  return nearestRotation(r);
}

// Similarity that moves points to zero mean and unit mean distance (Hartley).
Eigen::Matrix3d normaliser(std::span<const Eigen::Vector2d> pts) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  double dist = 0;
  for (const auto& p : pts) dist += (p - mean).norm();
  dist = dist > 0 ? dist / static_cast<double>(pts.size()) : 1.0;
  const double s = std::sqrt(2.0) / dist;
  Eigen::Matrix3d t;
  t << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
  return t;
}

// Plane -> pixel homography with h33 = 1, least squares on normalised coordinates.
Result<Eigen::Matrix3d> homography(std::span<const PlanarObservation> obs) {
  std::vector<Eigen::Vector2d> plane, pixel;
  plane.reserve(obs.size());
  pixel.reserve(obs.size());
  for (const auto& o : obs) plane.push_back(o.planePoint), pixel.push_back(o.pixel);
  const Eigen::Matrix3d tp = normaliser(plane), tx = normaliser(pixel);
  Eigen::Matrix<double, 8, 8> ata = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 1> atb = Eigen::Matrix<double, 8, 1>::Zero();
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const Eigen::Vector2d X = (tp * plane[i].homogeneous()).head<2>();
    const Eigen::Vector2d u = (tx * pixel[i].homogeneous()).head<2>();
    Eigen::Matrix<double, 8, 1> a1, a2;
    a1 << X.x(), X.y(), 1, 0, 0, 0, -u.x() * X.x(), -u.x() * X.y();
    a2 << 0, 0, 0, X.x(), X.y(), 1, -u.y() * X.x(), -u.y() * X.y();
    ata += a1 * a1.transpose() + a2 * a2.transpose();
    atb += a1 * u.x() + a2 * u.y();
  }
  Eigen::LDLT<Eigen::Matrix<double, 8, 8>> ldlt(ata);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive())
    return fail(ErrorCode::InvalidArgument, "degenerate marker corners (homography)");
  const Eigen::Matrix<double, 8, 1> h = ldlt.solve(atb);
  if (!h.allFinite()) return fail(ErrorCode::InvalidArgument, "degenerate marker corners (homography)");
  Eigen::Matrix3d hn;
  hn << h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], 1;
  return tx.inverse() * hn * tp;
}

// Translation by least squares with the rotation fixed (Kato & Billinghurst). With
// one view given, every observation is taken as seen by it, whatever its index.
Eigen::Vector3d translationGivenRotation(std::span<const ViewModel> views, std::span<const PlanarObservation> obs,
                                         const Eigen::Matrix3d& R) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const auto& o : obs) {
    const ViewModel& v = views.size() == 1 ? views[0] : views[static_cast<std::size_t>(o.view)];
    const Eigen::Matrix<double, 3, 4> M = v.K * v.T_view_left.matrix().topRows<3>();
    const Eigen::Vector3d X = R * Eigen::Vector3d(o.planePoint.x(), o.planePoint.y(), 0);
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector4d q = M.row(j).transpose() - o.pixel[j] * M.row(2).transpose();
      // q . (X + t, 1) = 0  ->  q3 . t = -(q3 . X + q(3))
      ata += q.head<3>() * q.head<3>().transpose();
      atb += q.head<3>() * -(q.head<3>().dot(X) + q(3));
    }
  }
  return ata.ldlt().solve(atb);
}

}  // namespace

Result<Eigen::Isometry3d> solveMonoLinear(const Eigen::Matrix3d& K, std::span<const PlanarObservation> obs) {
  if (obs.size() < 4) return fail(ErrorCode::InvalidArgument, "mono pose needs at least 4 points");
  auto H = homography(obs);
  if (!H) return std::unexpected(H.error());
  const Eigen::Matrix3d m = K.inverse() * *H;  // eq. 3.12, up to scale
  double lambda = 2.0 / (m.col(0).norm() + m.col(1).norm());
  if (m(2, 2) * lambda < 0) lambda = -lambda;  // the marker is in front of the camera
  const Eigen::Matrix3d R = rotationFromColumns(lambda * m.col(0), lambda * m.col(1));
  const ViewModel view{K, Eigen::Isometry3d::Identity()};
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = R;
  pose.translation() = translationGivenRotation(std::span(&view, 1), obs, R);
  return pose;
}

Result<Eigen::Isometry3d> solveMultiViewLinear(std::span<const ViewModel> views,
                                               std::span<const PlanarObservation> obs) {
  if (obs.size() < 4) return fail(ErrorCode::InvalidArgument, "multi-view pose needs at least 4 points");
  using Matrix9d = Eigen::Matrix<double, 9, 9>;
  using Vector9d = Eigen::Matrix<double, 9, 1>;
  Matrix9d ata = Matrix9d::Zero();
  Vector9d atb = Vector9d::Zero();
  for (const auto& o : obs) {
    const ViewModel& v = views[static_cast<std::size_t>(o.view)];
    const Eigen::Matrix<double, 3, 4> M = v.K * v.T_view_left.matrix().topRows<3>();  // eq. 3.15
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector4d q = M.row(j).transpose() - o.pixel[j] * M.row(2).transpose();  // eq. 3.17
      Vector9d a;
      a << o.planePoint.x() * q.head<3>(), o.planePoint.y() * q.head<3>(), q.head<3>();
      ata += a * a.transpose();
      atb += a * -q(3);
    }
  }
  Eigen::LDLT<Matrix9d> ldlt(ata);  // eq. 3.21 in the least-squares sense
  if (ldlt.info() != Eigen::Success)
    return fail(ErrorCode::InvalidArgument, "degenerate multi-view system");
  const Vector9d x = ldlt.solve(atb);
  if (!x.allFinite() || x.head<3>().norm() < 1e-12 || x.segment<3>(3).norm() < 1e-12)
    return fail(ErrorCode::InvalidArgument, "degenerate multi-view system (no baseline?)");
  const Eigen::Matrix3d R = rotationFromColumns(x.head<3>(), x.segment<3>(3));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = R;
  pose.translation() = translationGivenRotation(views, obs, R);
  return pose;
}

namespace {

constexpr double kBehindCameraPx = 1e6;

struct Residual {
  Eigen::Vector2d r;
  bool valid;
};

Residual residual(const ViewModel& v, const Eigen::Vector3d& Xv, const Eigen::Vector2d& pixel) {
  if (Xv.z() <= 1e-9) return {Eigen::Vector2d::Constant(kBehindCameraPx), false};
  const Eigen::Vector3d p = v.K * Xv;
  return {p.head<2>() / p.z() - pixel, true};
}

double huberCost(double r, double k) { return (k <= 0 || r <= k) ? 0.5 * r * r : k * (r - 0.5 * k); }
double huberWeight(double r, double k) { return (k <= 0 || r <= k) ? 1.0 : k / r; }

double totalCost(std::span<const ViewModel> views, std::span<const Observation> obs, const Eigen::Matrix3d& R,
                 const Eigen::Vector3d& t, double k) {
  double cost = 0;
  for (const auto& o : obs) {
    const ViewModel& v = views[static_cast<std::size_t>(o.view)];
    cost += huberCost(residual(v, v.T_view_left * (R * o.boardPoint + t), o.pixel).r.norm(), k);
  }
  return cost;
}

// Gauss-Newton system of the weighted problem around (R, t): the increment is
// (omega, dt) with R' = Exp(omega) R, t' = t + dt.
void normalEquations(std::span<const ViewModel> views, std::span<const Observation> obs, const Eigen::Matrix3d& R,
                     const Eigen::Vector3d& t, double k, Matrix6d& H, Vector6d& g) {
  H.setZero();
  g.setZero();
  for (const auto& o : obs) {
    const ViewModel& v = views[static_cast<std::size_t>(o.view)];
    const Eigen::Vector3d RX = R * o.boardPoint;
    const Eigen::Vector3d Xv = v.T_view_left * (RX + t);
    const Residual res = residual(v, Xv, o.pixel);
    if (!res.valid) continue;
    const double z = Xv.z(), fx = v.K(0, 0), fy = v.K(1, 1), s = v.K(0, 1);
    Eigen::Matrix<double, 2, 3> dproj;
    dproj << fx / z, s / z, -(fx * Xv.x() + s * Xv.y()) / (z * z), 0, fy / z, -fy * Xv.y() / (z * z);
    const Eigen::Matrix<double, 2, 3> dXl = dproj * v.T_view_left.linear();
    Eigen::Matrix<double, 2, 6> J;
    J << dXl * -skew(RX), dXl;
    const double w = huberWeight(res.r.norm(), k);
    H += w * J.transpose() * J;
    g += w * J.transpose() * res.r;
  }
}

}  // namespace

double reprojectionRms(std::span<const ViewModel> views, std::span<const Observation> obs,
                       const Eigen::Isometry3d& T_left_board) {
  if (obs.empty()) return 0;
  double sum = 0;
  for (const auto& o : obs) {
    const ViewModel& v = views[static_cast<std::size_t>(o.view)];
    sum += residual(v, v.T_view_left * (T_left_board * o.boardPoint), o.pixel).r.squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(obs.size()));
}

LmResult refinePose(std::span<const ViewModel> views, std::span<const Observation> obs,
                    const Eigen::Isometry3d& initial, const LmSettings& settings) {
  LmResult out;
  Eigen::Matrix3d R = nearestRotation(initial.linear());
  Eigen::Vector3d t = initial.translation();
  const double k = settings.huberPx;
  double cost = totalCost(views, obs, R, t, k);
  double lambda = 1e-3;
  Matrix6d H;
  Vector6d g;
  out.initialRmsPx = reprojectionRms(views, obs, initial);
  out.initialCost = cost;
  for (out.iterations = 0; out.iterations < settings.maxIterations; ++out.iterations) {
    normalEquations(views, obs, R, t, k, H, g);
    if (g.lpNorm<Eigen::Infinity>() < 1e-12) {
      out.converged = true;
      break;
    }
    bool improved = false;
    for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
      Matrix6d damped = H;
      damped.diagonal() += lambda * (H.diagonal().array() + 1e-12).matrix();
      const Vector6d delta = damped.ldlt().solve(-g);
      if (!delta.allFinite()) break;
      auto stepped = [&](double scale, Eigen::Matrix3d& Rs, Eigen::Vector3d& ts) {
        const Vector6d d = scale * delta;
        const double angle = d.head<3>().norm();
        Rs = (angle > 0 ? Eigen::AngleAxisd(angle, d.head<3>() / angle).toRotationMatrix() : Eigen::Matrix3d::Identity()) * R;
        ts = t + d.tail<3>();
        return totalCost(views, obs, Rs, ts, k);
      };
      Eigen::Matrix3d Rn;
      Eigen::Vector3d tn;
      double newCost = stepped(1.0, Rn, tn);
      if (newCost < cost) {
        // Huber weights understate the curvature of residuals past the threshold, so the
        // step falls short and LM would crawl at a linear rate: try longer steps along it.
        for (double scale = 2; scale <= 16; scale *= 2) {
          Eigen::Matrix3d Rl;
          Eigen::Vector3d tl;
          const double longer = stepped(scale, Rl, tl);
          if (!(longer < newCost)) break;
          newCost = longer, Rn = Rl, tn = tl;
        }
        const double gain = cost - newCost;
        R = Rn, t = tn, cost = newCost;
        lambda = std::max(lambda / 10, 1e-9);
        improved = true;
        // Converged by Ceres' default tolerances: the cost changed by less than a millionth
        // (function tolerance 1e-6), or the step is below 1e-8 of the parameters. With pixel
        // noise in the residuals Gauss-Newton converges only linearly near the minimum; the
        // old 1e-9 cost tolerance let it creep through 100 iterations of micro-radian steps.
        const double parameterNorm = std::sqrt(t.squaredNorm() + 3.0);  // rotation: O(1) radians
        if (gain < 1e-6 * cost || delta.norm() < 1e-8 * parameterNorm) out.converged = true;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) {
      out.converged = true;  // no descent direction left: a minimum to machine precision
      break;
    }
    if (out.converged) break;
  }
  out.T_left_board.linear() = R;
  out.T_left_board.translation() = t;
  out.rmsPx = reprojectionRms(views, obs, out.T_left_board);
  out.finalCost = cost;
  return out;
}

}  // namespace imp::tracking
