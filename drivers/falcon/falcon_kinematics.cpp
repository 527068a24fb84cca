#include "drivers/falcon/falcon_kinematics.hpp"

#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace imp::drivers::falcon {
namespace {

using G = FalconGeometry;
constexpr double kDeg = std::numbers::pi / 180;

// One arm's view of the grip position p (mm): its radial (u), tangential (v) and
// axial (w) coordinates, and their derivatives by p.
struct ArmCoords {
  double u, v, w;
  Eigen::Vector3d du, dv;
};

ArmCoords armCoords(int arm, const Eigen::Vector3d& p) {
  const double phi = G::phiDeg[static_cast<std::size_t>(arm)] * kDeg;
  const double cp = std::cos(phi), sp = std::sin(phi);
  return {-G::r + cp * p.x() + sp * p.y(), -G::s + cp * p.y() - sp * p.x(), p.z(),
          Eigen::Vector3d(cp, sp, 0), Eigen::Vector3d(-sp, cp, 0)};
}

// The closure of arm `arm`: (u + c - a cos t)^2 + (w - a sin t)^2 - (sqrt(b^2 - (v+f)^2) + d + e)^2,
// with its gradient by p (mm) and its derivative by theta. Nothing where (v+f) > b.
struct Closure {
  double g;
  Eigen::Vector3d dp;
  double dtheta;
};

std::optional<Closure> closure(int arm, const Eigen::Vector3d& p, double theta) {
  const ArmCoords k = armCoords(arm, p);
  const double q = k.v + G::f;
  const double r2 = G::b * G::b - q * q;
  if (!(r2 > 1e-9)) return std::nullopt;
  const double R = std::sqrt(r2), K = R + G::d + G::e;
  const double U = k.u + G::c - G::a * std::cos(theta), W = k.w - G::a * std::sin(theta);
  Closure cl;
  cl.g = U * U + W * W - K * K;
  cl.dp = 2 * U * k.du + 2 * W * Eigen::Vector3d::UnitZ() + 2 * K * q / R * k.dv;
  cl.dtheta = 2 * G::a * (U * std::sin(theta) - W * std::cos(theta));
  return cl;
}

struct Linearised {
  Eigen::Vector3d g;
  Eigen::Matrix3d gp;      // rows: dg_i/dp
  Eigen::Vector3d gtheta;  // dg_i/dtheta_i (G_theta is diagonal)
};

std::optional<Linearised> linearise(const Angles& theta, const Eigen::Vector3d& pmm) {
  Linearised l;
  for (int i = 0; i < 3; ++i) {
    auto cl = closure(i, pmm, theta[static_cast<std::size_t>(i)]);
    if (!cl) return std::nullopt;
    l.g[i] = cl->g, l.gp.row(i) = cl->dp.transpose(), l.gtheta[i] = cl->dtheta;
  }
  return l;
}

}  // namespace

double encoderToAngle(std::int16_t count) {
  const double deg = count * G::kShaftMm * 360.0 / (G::kCountsPerMotorTurn * G::kDrumMm) + G::kZeroDeg;
  return deg * kDeg;
}

Eigen::Vector3d workspaceCentre() { return {0, 0, 0.125}; }

std::optional<Angles> inverseKinematics(const Eigen::Vector3d& p) {
  const Eigen::Vector3d pmm = p * 1000;
  Angles theta{};
  for (int i = 0; i < 3; ++i) {
    const ArmCoords k = armCoords(i, pmm);
    const double q = k.v + G::f;
    if (std::abs(q) >= G::b) return std::nullopt;
    const double K = std::sqrt(G::b * G::b - q * q) + G::d + G::e;
    // The closure as l2 t^2 + l1 t + l0 = 0 in t = tan(theta/2).
    const double A = (k.u + G::c) * (k.u + G::c) + G::a * G::a + k.w * k.w - K * K;
    const double l0 = A - 2 * G::a * (k.u + G::c), l1 = -4 * G::a * k.w, l2 = A + 2 * G::a * (k.u + G::c);
    const double disc = l1 * l1 - 4 * l2 * l0;
    if (disc < 0 || std::abs(l2) < 1e-12) return std::nullopt;
    // The root with the upper arm above the parallelogram (libnifalcon's choice).
    theta[static_cast<std::size_t>(i)] = 2 * std::atan((-l1 - std::sqrt(disc)) / (2 * l2));
  }
  return theta;
}

Result<Eigen::Vector3d> forwardKinematics(const Angles& theta, const Eigen::Vector3d* guess) {
  Eigen::Vector3d pmm = (guess ? *guess : workspaceCentre()) * 1000;
  for (int iter = 0; iter < 30; ++iter) {
    auto l = linearise(theta, pmm);
    if (!l) return fail(ErrorCode::InvalidArgument, "Falcon forward kinematics: an arm is out of reach");
    Eigen::FullPivLU<Eigen::Matrix3d> lu(l->gp);
    if (!lu.isInvertible()) return fail(ErrorCode::InvalidArgument, "Falcon forward kinematics: singular configuration");
    const Eigen::Vector3d step = lu.solve(l->g);
    pmm -= step;
    if (step.norm() < 1e-9) return Eigen::Vector3d(pmm / 1000);
  }
  return fail(ErrorCode::InvalidArgument, "Falcon forward kinematics: Newton did not converge");
}

Result<Eigen::Matrix3d> jacobian(const Angles& theta, const Eigen::Vector3d& p) {
  auto l = linearise(theta, p * 1000);
  if (!l) return fail(ErrorCode::InvalidArgument, "Falcon Jacobian: an arm is out of reach");
  Eigen::FullPivLU<Eigen::Matrix3d> lu(l->gp);
  if (!lu.isInvertible()) return fail(ErrorCode::InvalidArgument, "Falcon Jacobian: singular configuration");
  const Eigen::Matrix3d dpmm = -lu.solve(Eigen::Matrix3d(l->gtheta.asDiagonal()));
  return Eigen::Matrix3d(dpmm / 1000);
}

}  // namespace imp::drivers::falcon
