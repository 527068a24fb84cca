#include <gtest/gtest.h>

#include <random>

#include "runtime/core/yaml_loader.hpp"
#include "runtime/tracking/pose_filter.hpp"
#include "runtime/tracking/tracking_config.hpp"

namespace imp {
namespace {

Eigen::Isometry3d at(double x, double angle) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, 0.0, 0.5);
  p.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

TEST(PoseFilter, OffByDefaultPassesPosesThrough) {
  tracking::PoseFilter f;
  const Eigen::Isometry3d p = at(0.1, 0.2);
  EXPECT_TRUE(f.filter(p, 0).isApprox(p));
  EXPECT_TRUE(f.filter(at(0.3, 0.1), 33'000'000).isApprox(at(0.3, 0.1)));
}

TEST(PoseFilter, SmoothsJitterAtRestAndFollowsAMove) {
  tracking::PoseFilter f({.enabled = true, .minCutoffHz = 1.0, .beta = 0.5, .derivativeCutoffHz = 1.0});
  std::mt19937 rng(1);
  std::normal_distribution<double> jitter(0, 1e-3);  // 1 mm, 1 mrad
  double rawVar = 0, filteredVar = 0;
  const TimestampNs dt = 33'333'333;
  for (int i = 0; i < 300; ++i) {
    const double dx = jitter(rng);
    const Eigen::Isometry3d out = f.filter(at(dx, jitter(rng)), i * dt);
    if (i > 30) rawVar += dx * dx, filteredVar += std::pow(out.translation().x(), 2);
  }
  EXPECT_LT(filteredVar, 0.2 * rawVar);
  // A 10 cm move: after a second the filter has caught up to within 1 mm.
  Eigen::Isometry3d out;
  for (int i = 300; i < 330; ++i) out = f.filter(at(0.1, 0.0), i * dt);
  EXPECT_NEAR(out.translation().x(), 0.1, 1e-3);
}

TEST(TrackingConfig, ParsesAndRejectsBadValuesByKey) {
  auto ok = config::parseYaml("decimate: 3\nthreads: 2\nmin_white_black_diff: 30\nhuber_px: 0\nfilter: {enabled: true, beta: 1.5}\n", "run.yaml");
  ASSERT_TRUE(ok);
  auto c = tracking::parseTrackingConfig(*ok);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_FLOAT_EQ(c->detector.decimate, 3.0f);
  EXPECT_EQ(c->detector.threads, 2);
  EXPECT_EQ(c->detector.minWhiteBlackDiff, 30);
  EXPECT_DOUBLE_EQ(c->tracker.lm.huberPx, 0.0);
  EXPECT_TRUE(c->filter.enabled);
  EXPECT_DOUBLE_EQ(c->filter.beta, 1.5);
  auto bad = config::parseYaml("decimate: 0\n", "run.yaml");
  auto e = tracking::parseTrackingConfig(*bad);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("run.yaml:1: decimate: must be 1..8"), std::string::npos) << e.error().message;
  auto dim = config::parseYaml("min_white_black_diff: 300\n", "run.yaml");
  EXPECT_NE(tracking::parseTrackingConfig(*dim).error().message.find("min_white_black_diff: must be 0..255"), std::string::npos);
  auto typo = config::parseYaml("decimte: 2\n", "run.yaml");
  EXPECT_NE(tracking::parseTrackingConfig(*typo).error().message.find("unknown key 'decimte'"), std::string::npos);
  EXPECT_FALSE(c->roi.tileSearch);  // the whole-frame search by default
  auto tiles = config::parseYaml("search: tiles\n", "run.yaml");
  auto t = tracking::parseTrackingConfig(*tiles);
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_TRUE(t->roi.tileSearch);
  auto half = config::parseYaml("search: half\n", "run.yaml");
  EXPECT_NE(tracking::parseTrackingConfig(*half).error().message.find("run.yaml:1: search: must be full or tiles"),
            std::string::npos);
}

}  // namespace
}  // namespace imp
