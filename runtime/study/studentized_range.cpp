#include "runtime/study/studentized_range.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

// The studentized range Q = R / S of k standard normal samples (range R) over an
// independent S with nu S^2 ~ chi^2(nu), as in Copenhaver & Holland (1988), "Computation
// of the distribution of the maximum studentized range statistic with application to
// multiple significance testing of simple effects", J. Statist. Comput. Simul. 30(1),
// 1-15 - the method of R's ptukey - as two nested integrals:
//
//   range of k normals:  W(w; k)      = k * Int_{-inf}^{inf} phi(z) [Phi(z) - Phi(z - w)]^(k-1) dz
//   studentized:         P(Q <= q)    = Int_0^inf f_S(s) W(q s; k) ds,
//                        f_S(s)       = 2 nu s * f_chi2(nu s^2; nu)   (S = sqrt(chi2_nu / nu))
//
// Both integrals by adaptive 61-point Gauss-Kronrod (fewer subdivisions than 15 or 31
// points: 3x faster for the same digits) over the ranges where their weights are not
// negligible (the normal density beyond 8.5 SD - it weights the whole inner integrand -
// and the chi density beyond its 1e-14 tails contribute less than the 1e-10 that the
// p-values are good to).
namespace imp::study {
namespace {

using boost::math::quadrature::gauss_kronrod;

constexpr double kZLimit = 8.5;            // phi(8.5) ~ 1e-16
constexpr double kChiTail = 1e-14;         // chi^2 mass left out at either end
constexpr double kInnerTolerance = 1e-11;  // relative; the outer integral's is looser, so that
constexpr double kOuterTolerance = 1e-10;  // the inner's rounding does not make it subdivide
constexpr unsigned kMaxDepth = 12;

// Boost computes double distributions in long double by default: 4x slower here, for
// digits beyond what the integrals keep.
using Policy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
const boost::math::normal_distribution<double, Policy> kStandardNormal;

// Phi(z) - Phi(z - w) without cancellation. A narrow slice (w small: the range of groups
// whose means all but agree) is the integral of phi over it, by 10-point Gauss-Legendre
// (exact to rounding for w <= kNarrowSlice): as a difference of two nearly equal CDFs it
// keeps only the digits of w above the rounding of 1, and that noise made the adaptive quadratures
// subdivide to their depth at every point - `imp study report` never returned on two
// groups with equal means up to rounding. A wide one near the upper tail is the
// difference of the upper tails, which do not cancel there.
constexpr double kNarrowSlice = 0.25;

double normalMass(double z, double w) {
  if (w <= kNarrowSlice) {
    // Over [0, w] below z, not [z - w, z]: z - w rounds, and w with it.
    auto density = [z](double u) { return boost::math::pdf(kStandardNormal, z - u); };
    return boost::math::quadrature::gauss<double, 10>::integrate(density, 0.0, w);
  }
  if (z - w / 2 > 0)
    return boost::math::cdf(complement(kStandardNormal, z - w)) - boost::math::cdf(complement(kStandardNormal, z));
  return boost::math::cdf(kStandardNormal, z) - boost::math::cdf(kStandardNormal, z - w);
}

// P(range of k standard normals <= w).
double rangeCdf(double w, int k) {
  if (w <= 0) return 0;
  auto integrand = [w, k](double z) {
    return boost::math::pdf(kStandardNormal, z) * std::pow(normalMass(z, w), k - 1);
  };
  const double value = gauss_kronrod<double, 61>::integrate(integrand, -kZLimit, kZLimit, kMaxDepth, kInnerTolerance);
  return std::min(1.0, k * value);
}

}  // namespace

double studentizedRangeCdf(double q, int k, double df) {
  if (k < 2 || !(df > 0) || std::isnan(q)) return std::numeric_limits<double>::quiet_NaN();
  if (q <= 0) return 0;
  if (std::isinf(q)) return 1;
  if (std::isinf(df)) return rangeCdf(q, k);
  const boost::math::chi_squared_distribution<double, Policy> chi2(df);
  const double sLow = std::sqrt(boost::math::quantile(chi2, kChiTail) / df);
  const double sHigh = std::sqrt(boost::math::quantile(complement(chi2, kChiTail)) / df);
  auto integrand = [&](double s) { return 2 * df * s * boost::math::pdf(chi2, df * s * s) * rangeCdf(q * s, k); };
  const double value = gauss_kronrod<double, 61>::integrate(integrand, sLow, sHigh, kMaxDepth, kOuterTolerance);
  return std::clamp(value, 0.0, 1.0);
}

double studentizedRangeQuantile(double probability, int k, double df) {
  if (!(probability > 0 && probability < 1) || k < 2 || !(df > 0)) return std::numeric_limits<double>::quiet_NaN();
  double high = 2;
  while (studentizedRangeCdf(high, k, df) < probability) {
    high *= 2;
    if (high > 1e6) return std::numeric_limits<double>::infinity();  // beyond any table's range
  }
  auto offset = [&](double q) { return studentizedRangeCdf(q, k, df) - probability; };
  std::uintmax_t iterations = 100;
  const auto bracket = boost::math::tools::toms748_solve(offset, 0.0, high, -probability, offset(high),
                                                         boost::math::tools::eps_tolerance<double>(30), iterations);
  return (bracket.first + bracket.second) / 2;
}

}  // namespace imp::study
