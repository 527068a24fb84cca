#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <random>

#include "runtime/bench/pose_bound.hpp"
#include "runtime/bench/tracking_bench.hpp"
#include "runtime/core/json.hpp"

namespace imp {
namespace {

// Without corner noise every method recovers the spiral's poses exactly: the
// harness (rig, spiral, corner order for OpenCV, error measures) is right.
TEST(TrackingBench, NoiseFreeRunsAreExactForEveryMethod) {
  bench::TrackingBenchOptions o;
  o.positions = 40;
  o.runs = 1;
  o.noisePx = 0;
  auto r = bench::runTrackingBench(o);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->poses, 40);
  EXPECT_EQ(r->divergences, 0);
  for (int m = 0; m < bench::kMethods; ++m) {
    EXPECT_LT(r->transErrMmAt2m[m], 1e-3) << bench::kMethodNames[m];
    EXPECT_LT(r->rotErrDegAt2m[m], 1e-4) << bench::kMethodNames[m];
  }
}

TEST(TrackingBench, NoiseGrowsWithDistanceAndStereoLmBeatsMonoLm) {
  bench::TrackingBenchOptions o;
  o.positions = 60;
  o.runs = 10;
  auto r = bench::runTrackingBench(o);
  ASSERT_TRUE(r);
  ASSERT_GE(r->bins.size(), 10u);
  const auto& nearBin = r->bins.front();
  const auto& farBin = r->bins.back();
  EXPECT_LT(nearBin.transErrMm[1], farBin.transErrMm[1]);  // mono LM
  EXPECT_LT(r->transErrMmAt2m[3], r->transErrMmAt2m[1]);    // stereo LM < mono LM
  EXPECT_LT(r->transErrMmAt2m[1], r->transErrMmAt2m[0]);    // LM < linear
  // Smaller markers against the same baseline: stereo gains more over mono.
  ASSERT_GE(r->boundRatioByMarkerSize.size(), 3u);
  for (std::size_t k = 1; k < r->boundRatioByMarkerSize.size(); ++k)
    EXPECT_LT(r->boundRatioByMarkerSize[k - 1].second, r->boundRatioByMarkerSize[k].second);
  const auto dir = std::filesystem::temp_directory_path() / ("imp_tb_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(bench::writeTrackingBenchFiles(*r, dir.string()));
  EXPECT_GT(std::filesystem::file_size(dir / "tracking_translation.png"), 1000u);
  EXPECT_TRUE(std::filesystem::exists(dir / "tracking_bench.csv"));
  std::filesystem::remove_all(dir);
}

// The bound is what plain least squares reaches: LM without the Huber loss, on
// Gaussian corner noise, scatters as sigma^2 (J^T J)^-1 predicts, mono and stereo.
TEST(PoseBound, LeastSquaresLmScattersAsTheBoundPredicts) {
  Eigen::Matrix3d K;
  K << 800, 0, 400, 0, 800, 300, 0, 0, 1;
  tracking::ViewModel views[2] = {{K, Eigen::Isometry3d::Identity()}, {K, Eigen::Isometry3d::Identity()}};
  views[1].T_view_left.translation() = Eigen::Vector3d(-0.06, 0, 0);
  const double h = 0.04;
  const Eigen::Vector3d corners[4] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = Eigen::AngleAxisd(M_PI + 0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  truth.translation() = Eigen::Vector3d(0.03, -0.02, 0.8);
  const double sigma = 1.0;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0, sigma);
  for (int nViews : {1, 2}) {
    const auto v = std::span<const tracking::ViewModel>(views, static_cast<std::size_t>(nViews));
    const Eigen::Matrix3d predicted = bench::translationCovariance(v, corners, truth, sigma * sigma);
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    constexpr int kDraws = 2000;
    for (int i = 0; i < kDraws; ++i) {
      std::vector<tracking::Observation> obs;
      for (int k = 0; k < nViews; ++k)
        for (const Eigen::Vector3d& c : corners) {
          const Eigen::Vector3d q = K * (views[k].T_view_left * (truth * c));
          obs.push_back({c, q.head<2>() / q.z() + Eigen::Vector2d(noise(rng), noise(rng)), k});
        }
      const auto lm = tracking::refinePose(v, obs, truth, {.huberPx = 0});
      const Eigen::Vector3d e = lm.T_left_board.translation() - truth.translation();
      scatter += e * e.transpose() / kDraws;
    }
    EXPECT_NEAR(std::sqrt(scatter.trace()), std::sqrt(predicted.trace()), 0.1 * std::sqrt(predicted.trace()))
        << nViews << " view(s)";
    EXPECT_NEAR(std::sqrt(scatter(2, 2)), std::sqrt(predicted(2, 2)), 0.1 * std::sqrt(predicted(2, 2)));
  }
  // Stereo adds the baseline's information: a smaller bound.
  EXPECT_LT(bench::translationCovariance(views, corners, truth, 1).trace(),
            bench::translationCovariance(std::span(views, 1), corners, truth, 1).trace());
}

// A run where the marker never came near 2 m has no figures there: JSON null, not the
// "nan" printf wrote, which no JSON reader accepts.
TEST(TrackingBench, JsonReadsBackWithNullForMissingFigures) {
  bench::TrackingBenchResult r;
  r.transErrMmAt2m.fill(NAN);
  r.rotErrDegAt2m.fill(0.123456789);
  r.timeUs.fill(12.5);
  r.boundTransMmAt2m = {NAN, 2.5};
  r.boundRatioByMarkerSize = {{0.015, 0.17251}};
  r.poses = 7;
  auto j = json::parseJson(bench::trackingBenchJson(r), "tracking bench");
  ASSERT_TRUE(j) << j.error().message;
  EXPECT_TRUE((*j)["trans_err_mm_at_2m"]["stereo_lm"].is_null());
  EXPECT_DOUBLE_EQ((*j)["rot_err_deg_at_2m"]["opencv"].get<double>(), 0.12346);
  EXPECT_TRUE((*j)["ls_bound_trans_mm_at_2m"]["mono"].is_null());
  EXPECT_DOUBLE_EQ((*j)["ls_bound_ratio_at_2m_by_marker_m"]["0.015"].get<double>(), 0.173);
  EXPECT_EQ((*j)["poses"], 7);
}

}  // namespace
}  // namespace imp
