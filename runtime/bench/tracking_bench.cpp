#include "runtime/bench/tracking_bench.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <opencv2/calib3d.hpp>
#include <random>

#include "hal/clock.hpp"
#include "runtime/bench/plot.hpp"
#include "runtime/bench/pose_bound.hpp"
#include "runtime/core/file_write.hpp"
#include "runtime/core/json.hpp"
#include "runtime/tracking/pose_estimator.hpp"

namespace imp::bench {
namespace {

using tracking::Observation;
using tracking::PlanarObservation;
using tracking::ViewModel;

struct Rig {
  Eigen::Matrix3d K;
  Eigen::Isometry3d T_L_G, T_R_G;
  ViewModel views[2];
};

Rig seedRig() {
  Rig rig;
  rig.K << 3200, 0, 512, 0, 3200, 376, 0, 0, 1;
  rig.T_L_G = Eigen::Isometry3d::Identity();
  rig.T_L_G.linear() = Eigen::AngleAxisd(-0.06, Eigen::Vector3d::UnitY()).toRotationMatrix();
  rig.T_L_G.translation() = Eigen::Vector3d(0.03, 0, 0);
  rig.T_R_G = Eigen::Isometry3d::Identity();
  rig.T_R_G.linear() = Eigen::AngleAxisd(0.06, Eigen::Vector3d::UnitY()).toRotationMatrix();
  rig.T_R_G.translation() = Eigen::Vector3d(-0.03, 0, 0);
  rig.views[0] = {rig.K, Eigen::Isometry3d::Identity()};
  rig.views[1] = {rig.K, rig.T_R_G * rig.T_L_G.inverse()};
  return rig;
}

// The marker on the spiral (global frame, between the cameras), facing the rig
// with a varying tilt.
Eigen::Isometry3d spiralPose(const TrackingBenchOptions& o, int i) {
  const double s = o.positions > 1 ? static_cast<double>(i) / (o.positions - 1) : 0.0;
  const double z = o.minDistanceM + s * (o.maxDistanceM - o.minDistanceM);
  const double theta = 6 * M_PI * s, r = 0.05 * z;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Tag z (out of the tag) points back at the cameras.
  T.linear() = (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(0.35 * std::sin(5 * theta), Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(0.25 * std::cos(3 * theta), Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(r * std::cos(theta), 0.75 * r * std::sin(theta), z);
  return T;
}

bool project(const Rig& rig, int view, const Eigen::Isometry3d& T_L_m, const Eigen::Vector3d& p, Eigen::Vector2d& px) {
  const Eigen::Vector3d X = rig.views[view].T_view_left * (T_L_m * p);
  if (X.z() <= 0) return false;
  const Eigen::Vector3d q = rig.K * X;
  px = q.head<2>() / q.z();
  return px.x() >= 0 && px.y() >= 0 && px.x() <= 1023 && px.y() <= 767;
}

double rotErrDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

struct Accumulator {
  std::vector<DistanceBin> bins;
  std::array<double, kMethods> sum2mT{}, sum2mR{}, timeNs{};
  std::array<double, 2> sum2mBound{};
  int count2m = 0, bound2m = 0;
  double binWidth = 0.1, start = 0;

  DistanceBin& binAt(double distance) {
    return bins[std::clamp(static_cast<int>((distance - start) / binWidth), 0, static_cast<int>(bins.size()) - 1)];
  }
  static bool at2m(double distance) { return std::abs(distance - 2.0) <= 0.1; }
  void add(double distance, int method, double transMm, double rotDeg) {
    DistanceBin& bin = binAt(distance);
    bin.transErrMm[method] += transMm;
    bin.rotErrDeg[method] += rotDeg;
    if (at2m(distance)) sum2mT[method] += transMm, sum2mR[method] += rotDeg;
  }
  void addBound(double distance, double monoMm, double stereoMm) {
    DistanceBin& bin = binAt(distance);
    bin.boundTransMm[0] += monoMm, bin.boundTransMm[1] += stereoMm, ++bin.boundPositions;
    if (at2m(distance)) sum2mBound[0] += monoMm, sum2mBound[1] += stereoMm, ++bound2m;
  }
};

Eigen::Isometry3d fromCv(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R.at<double>(r, c);
    T.translation()[r] = tvec.at<double>(r);
  }
  return T;
}

// sqrt(trace) of the stereo bound over that of the mono bound, over the spiral's
// positions within 0.1 m of 2 m (independent of the noise level).
double boundRatioAt2m(const TrackingBenchOptions& o, const Rig& rig, double markerSize) {
  const double h = markerSize / 2;
  const Eigen::Vector3d corners[4] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  double mono = 0, stereo = 0;
  for (int i = 0; i < o.positions; ++i) {
    const Eigen::Isometry3d T_G_m = spiralPose(o, i);
    if (!Accumulator::at2m(T_G_m.translation().norm())) continue;
    const Eigen::Isometry3d T_L_m = rig.T_L_G * T_G_m;
    mono += std::sqrt(translationCovariance(std::span(rig.views, 1), corners, T_L_m, 1).trace());
    stereo += std::sqrt(translationCovariance(rig.views, corners, T_L_m, 1).trace());
  }
  return mono > 0 ? stereo / mono : NAN;
}

// What one noise draw's five solvers gave, with the LM runs' start points.
struct RunSolutions {
  std::array<Eigen::Isometry3d, kMethods> est;
  std::array<bool, kMethods> ok{};
  tracking::LmResult monoLm, stereoLm;
  Eigen::Isometry3d monoStart, stereoStart;
};

// The five methods on the same corners, each timed: mono/stereo x linear/LM, and OpenCV
// solvePnP(IPPE_SQUARE) + solvePnPRefineLM as the baseline.
struct Solvers {
  const Rig& rig;
  tracking::LmSettings lm;
  std::vector<cv::Point3d> cvObject;  // IPPE_SQUARE's order (-h, h), (h, h), (h, -h), (-h, -h): our 3, 2, 1, 0
  cv::Mat cvK;

  Solvers(const Rig& r, const TrackingBenchOptions& o) : rig(r) {
    const double h = o.markerSizeM / 2;
    lm.huberPx = o.huberPx;
    cvObject = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
    cvK = (cv::Mat_<double>(3, 3) << 3200, 0, 512, 0, 3200, 376, 0, 0, 1);
  }

  RunSolutions solve(std::span<const PlanarObservation> planar, std::span<const Observation> points,
                     Accumulator& acc) const {
    RunSolutions r;
    const auto planarLeft = planar.first(4);
    const auto pointsLeft = points.first(4);
    TimestampNs t = monotonicNowNs();
    auto mono = tracking::solveMonoLinear(rig.K, planarLeft);
    acc.timeNs[0] += monotonicNowNs() - t;
    if ((r.ok[0] = mono.has_value())) r.est[0] = *mono;
    t = monotonicNowNs();
    auto monoInit = tracking::solveMonoLinear(rig.K, planarLeft);
    if (monoInit) r.monoStart = *monoInit, r.monoLm = tracking::refinePose(std::span(rig.views, 1), pointsLeft, *monoInit, lm);
    acc.timeNs[1] += monotonicNowNs() - t;
    r.ok[1] = monoInit.has_value();
    r.est[1] = r.monoLm.T_left_board;
    t = monotonicNowNs();
    auto stereo = tracking::solveMultiViewLinear(rig.views, planar);
    acc.timeNs[2] += monotonicNowNs() - t;
    if ((r.ok[2] = stereo.has_value())) r.est[2] = *stereo;
    t = monotonicNowNs();
    auto stereoInit = tracking::solveMultiViewLinear(rig.views, planar);
    if (stereoInit) r.stereoStart = *stereoInit, r.stereoLm = tracking::refinePose(rig.views, points, *stereoInit, lm);
    acc.timeNs[3] += monotonicNowNs() - t;
    r.ok[3] = stereoInit.has_value();
    r.est[3] = r.stereoLm.T_left_board;
    solveOpenCv(points, acc, r);
    return r;
  }

  void solveOpenCv(std::span<const Observation> points, Accumulator& acc, RunSolutions& r) const {
    std::vector<cv::Point2d> image(4);
    for (int c = 0; c < 4; ++c) image[c] = {points[3 - c].pixel.x(), points[3 - c].pixel.y()};
    cv::Mat rvec, tvec;
    const TimestampNs t = monotonicNowNs();
    r.ok[4] = cv::solvePnP(cvObject, image, cvK, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE);
    if (r.ok[4]) cv::solvePnPRefineLM(cvObject, image, cvK, cv::noArray(), rvec, tvec);
    acc.timeNs[4] += monotonicNowNs() - t;
    if (r.ok[4]) r.est[4] = fromCv(rvec, tvec);
  }
};

// An LM run diverged when it did not converge, ended costlier than it began, or moved
// farther from the truth than a tenth of the distance.
void countDivergences(const RunSolutions& r, const Eigen::Isometry3d& T_L_m, double distance,
                      TrackingBenchResult& result) {
  for (auto [lmResult, start, good] : {std::tuple{&r.monoLm, &r.monoStart, r.ok[1]}, {&r.stereoLm, &r.stereoStart, r.ok[3]}}) {
    if (!good) continue;
    const double startErr = (start->translation() - T_L_m.translation()).norm();
    const double endErr = (lmResult->T_left_board.translation() - T_L_m.translation()).norm();
    const bool notConverged = !lmResult->converged;
    const bool worse = lmResult->finalCost > lmResult->initialCost * (1 + 1e-12);
    const bool farther = endErr > startErr + 0.1 * distance;
    if (notConverged || worse || farther) {
      ++result.divergences;
      result.notConverged += notConverged;
      result.endedFarther += farther;
    }
  }
}

void summarize(const Accumulator& acc, const TrackingBenchOptions& o, const Rig& rig, TrackingBenchResult& result) {
  for (std::size_t b = 0; b < acc.bins.size(); ++b) {
    DistanceBin bin = acc.bins[b];
    bin.distanceM = acc.start + (static_cast<double>(b) + 0.5) * acc.binWidth;
    if (bin.samples == 0) continue;
    for (int m = 0; m < kMethods; ++m) bin.transErrMm[m] /= bin.samples, bin.rotErrDeg[m] /= bin.samples;
    for (double& v : bin.boundTransMm) v /= bin.boundPositions;
    result.bins.push_back(bin);
  }
  for (int m = 0; m < kMethods; ++m) {
    result.transErrMmAt2m[m] = acc.count2m ? acc.sum2mT[m] / acc.count2m : NAN;
    result.rotErrDegAt2m[m] = acc.count2m ? acc.sum2mR[m] / acc.count2m : NAN;
    result.timeUs[m] = result.poses ? acc.timeNs[m] / 1e3 / result.poses : 0;
  }
  for (int k = 0; k < 2; ++k) result.boundTransMmAt2m[k] = acc.bound2m ? acc.sum2mBound[k] / acc.bound2m : NAN;
  for (double size : {0.01, 0.015, 0.02, 0.04, 0.08, 0.16})
    result.boundRatioByMarkerSize.emplace_back(size, boundRatioAt2m(o, rig, size));
}

}  // namespace

Result<TrackingBenchResult> runTrackingBench(const TrackingBenchOptions& o,
                                             const std::function<void(int, int)>& progress) {
  if (o.positions < 2 || o.runs < 1 || o.noisePx < 0 || o.markerSizeM <= 0 || o.minDistanceM >= o.maxDistanceM)
    return fail(ErrorCode::InvalidArgument, "bench tracking: bad options (positions >= 2, runs >= 1, min < max distance)");
  const Rig rig = seedRig();
  const Solvers solvers(rig, o);
  const double h = o.markerSizeM / 2;
  const Eigen::Vector3d corners[4] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  Accumulator acc;
  acc.start = o.minDistanceM;
  acc.bins.resize(static_cast<std::size_t>(std::ceil((o.maxDistanceM - o.minDistanceM) / acc.binWidth)) + 1);
  std::mt19937_64 rng(o.seed), boundRng(o.seed + 1);  // the bound's draws leave the corner noise as it was
  std::uniform_real_distribution<double> noise(-o.noisePx, o.noisePx);
  TrackingBenchResult result;
  std::vector<PlanarObservation> planar;
  std::vector<Observation> points;
  for (int i = 0; i < o.positions; ++i) {
    if (progress && (i % 50 == 0 || i == o.positions - 1)) progress(i + 1, o.positions);
    const Eigen::Isometry3d T_G_m = spiralPose(o, i);
    const Eigen::Isometry3d T_L_m = rig.T_L_G * T_G_m;
    const double distance = T_G_m.translation().norm();
    Eigen::Vector2d clean[2][4];
    bool visible = true;
    for (int v = 0; v < 2; ++v)
      for (int c = 0; c < 4; ++c) visible = visible && project(rig, v, T_L_m, corners[c], clean[v][c]);
    if (!visible) {
      ++result.skippedPositions;
      continue;
    }
    const double variance = o.noisePx * o.noisePx / 3;  // uniform noise in +-a has variance a^2 / 3
    acc.addBound(distance, 1e3 * meanErrorLength(translationCovariance(std::span(rig.views, 1), corners, T_L_m, variance), boundRng),
                 1e3 * meanErrorLength(translationCovariance(rig.views, corners, T_L_m, variance), boundRng));
    for (int run = 0; run < o.runs; ++run) {
      planar.clear();
      points.clear();
      for (int v = 0; v < 2; ++v)
        for (int c = 0; c < 4; ++c) {
          const Eigen::Vector2d px = clean[v][c] + Eigen::Vector2d(noise(rng), noise(rng));
          planar.push_back({corners[c].head<2>(), px, v});
          points.push_back({corners[c], px, v});
        }
      const RunSolutions r = solvers.solve(planar, points, acc);
      for (int m = 0; m < kMethods; ++m) {
        // A failed solve counts as a full-distance error rather than vanishing from the mean.
        const double transMm = r.ok[m] ? (r.est[m].translation() - T_L_m.translation()).norm() * 1e3 : distance * 1e3;
        acc.add(distance, m, transMm, r.ok[m] ? rotErrDeg(r.est[m], T_L_m) : 180.0);
      }
      countDivergences(r, T_L_m, distance, result);
      ++acc.binAt(distance).samples;
      if (Accumulator::at2m(distance)) ++acc.count2m;
      ++result.poses;
    }
  }
  if (result.poses == 0) return fail(ErrorCode::InvalidArgument, "bench tracking: the marker never was in both views");
  summarize(acc, o, rig, result);
  return result;
}

namespace {

using json::Json;

Json methodObject(const std::array<double, kMethods>& v) {
  Json o = Json::object();
  for (int m = 0; m < kMethods; ++m) o[kMethodNames[m]] = json::significant(v[m], 5);
  return o;
}

// Keyed by the marker edge in metres ("0.015"), as the table prints it.
Json ratioBySizeObject(const std::vector<std::pair<double, double>>& ratios) {
  Json o = Json::object();
  for (const auto& [size, ratio] : ratios) {
    char key[32];
    std::snprintf(key, sizeof key, "%g", size);
    o[key] = json::fixed(ratio, 3);
  }
  return o;
}

}  // namespace

std::string trackingBenchJson(const TrackingBenchResult& r) {
  const Json j = {{"trans_err_mm_at_2m", methodObject(r.transErrMmAt2m)},
                  {"rot_err_deg_at_2m", methodObject(r.rotErrDegAt2m)},
                  {"time_us", methodObject(r.timeUs)},
                  {"ls_bound_trans_mm_at_2m", {{"mono", json::significant(r.boundTransMmAt2m[0], 5)},
                                               {"stereo", json::significant(r.boundTransMmAt2m[1], 5)}}},
                  {"ls_bound_ratio_at_2m_by_marker_m", ratioBySizeObject(r.boundRatioByMarkerSize)},
                  {"divergences", r.divergences},
                  {"poses", r.poses}};
  return json::formatJson(j, json::Layout::Block) + "\n";
}

std::string trackingBenchTable(const TrackingBenchResult& r) {
  std::string s = "method          trans err @2m (mm)  rot err @2m (deg)  time/pose (us)\n";
  for (int m = 0; m < kMethods; ++m) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%-15s %18.2f %18.3f %15.1f\n", kMethodNames[m], r.transErrMmAt2m[m],
                  r.rotErrDegAt2m[m], r.timeUs[m]);
    s += buf;
  }
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "stereo LM / mono LM translation error at 2 m: %.3f (target <= 0.2)\n"
                "least-squares bound at 2 m (first-order, same corners): mono %.2f mm, stereo %.2f mm, ratio %.3f - the "
                "gain this marker and baseline allow\n"
                "stereo LM vs OpenCV time: %.2fx, mono LM vs OpenCV time: %.2fx\n"
                "%d poses per method, %d LM divergences (%d not converged, %d ended farther from the truth)\n",
                r.transErrMmAt2m[3] / r.transErrMmAt2m[1], r.boundTransMmAt2m[0], r.boundTransMmAt2m[1],
                r.boundTransMmAt2m[1] / r.boundTransMmAt2m[0], r.timeUs[4] / r.timeUs[3], r.timeUs[4] / r.timeUs[1],
                r.poses, r.divergences, r.notConverged, r.endedFarther);
  s += buf;
  s += "least-squares stereo/mono ratio at 2 m by marker edge:";
  for (std::size_t k = 0; k < r.boundRatioByMarkerSize.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%s %g m: %.3f", k ? "," : "", r.boundRatioByMarkerSize[k].first,
                  r.boundRatioByMarkerSize[k].second);
    s += buf;
  }
  return s + "\n";
}

Status writeTrackingBenchFiles(const TrackingBenchResult& r, const std::string& dir) {
  const std::string csv = dir + "/tracking_bench.csv";
  std::ostringstream out;
  out << "distance_m,samples";
  for (const char* name : kMethodNames) out << ",trans_err_mm_" << name << ",rot_err_deg_" << name;
  out << ",ls_bound_trans_mm_mono,ls_bound_trans_mm_stereo\n";
  for (const DistanceBin& b : r.bins) {
    out << b.distanceM << "," << b.samples;
    for (int m = 0; m < kMethods; ++m) out << "," << b.transErrMm[m] << "," << b.rotErrDeg[m];
    out << "," << b.boundTransMm[0] << "," << b.boundTransMm[1] << "\n";
  }
  if (auto s = files::writeAtomically(csv, out.str()); !s) return s;
  const unsigned colours[kMethods] = {0x3030e0, 0x0090ff, 0xe06020, 0x20a020, 0x909090};
  auto plot = [&](const char* title, const char* yLabel, bool rotation, std::initializer_list<int> methods,
                  bool withBounds = false) {
    PlotSpec p{title, "distance (m)", yLabel, {}, {}, true};
    for (const DistanceBin& b : r.bins) p.x.push_back(b.distanceM);
    for (int m : methods) {
      Series s{kMethodNames[m], {}, colours[m]};
      for (const DistanceBin& b : r.bins) s.y.push_back(rotation ? b.rotErrDeg[m] : b.transErrMm[m]);
      p.series.push_back(s);
    }
    for (int k = 0; withBounds && k < 2; ++k) {
      Series s{k ? "stereo LS bound" : "mono LS bound", {}, k ? 0x104010u : 0x003070u};
      for (const DistanceBin& b : r.bins) s.y.push_back(b.boundTransMm[k]);
      p.series.push_back(s);
    }
    return p;
  };
  if (auto s = writePlots(dir + "/tracking_translation.png",
                          {plot("Translation error, linear (Fig. 3.4 up)", "mm", false, {0, 2}),
                           plot("Translation error, optimised (Fig. 3.4 down)", "mm", false, {1, 3, 4}, true)});
      !s)
    return s;
  return writePlots(dir + "/tracking_rotation.png",
                    {plot("Rotation error, linear (Fig. 3.5 up)", "deg", true, {0, 2}),
                     plot("Rotation error, optimised (Fig. 3.5 down)", "deg", true, {1, 3, 4})});
}

}  // namespace imp::bench
