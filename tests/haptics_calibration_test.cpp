// The haptic calibration's fits and its session: exact recovery from noiseless pairs
// (affine, similarity, rigid), coplanar corners leaving the affine fit singular so the
// rigid one is used, a scale error seen by the similarity fit, the nearest rigid
// transform of an affine one; the session's buttons (edges, several samples, skip,
// auto-advance).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "runtime/haptics/calibration_fit.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/haptics/calibration_session.hpp"

namespace imp::haptics {
namespace {

Eigen::Isometry3d truth() {
  Eigen::Isometry3d T(Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitX()));
  T.translation() = Eigen::Vector3d(0.40, 0.06, -0.01);
  return T;
}

// Board points on a 3 x 3 grid at two heights (or one: coplanar), paired with where
// the device would measure them.
std::vector<PointPair> pairsFor(const Eigen::Affine3d& T_board_base, bool coplanar) {
  std::vector<PointPair> out;
  for (double x : {0.17, 0.22, 0.29})
    for (double y : {-0.02, 0.06, 0.14})
      for (double z : coplanar ? std::vector<double>{0.0} : std::vector<double>{0.0, 0.09}) {
        const Eigen::Vector3d board(x, y, z);
        out.push_back({T_board_base.inverse() * board, board});
      }
  return out;
}

TEST(CalibrationFit, NoiselessPairsGiveTheTransformBackByEveryFit) {
  const auto fits = fitCalibration(pairsFor(Eigen::Affine3d(truth().matrix()), false));
  ASSERT_TRUE(fits) << fits.error().message;
  for (const FitResult* f : {&fits->affine, &fits->similarity, &fits->rigid}) {
    EXPECT_LT(f->rmsMm, 1e-9) << f->method;
    EXPECT_TRUE(f->T_board_base.matrix().isApprox(truth().matrix(), 1e-9)) << f->method;
    ASSERT_EQ(f->residualMm.size(), 18u);
    EXPECT_TRUE(std::isfinite(f->condition)) << f->method;
  }
  EXPECT_NEAR(fits->similarity.scale, 1.0, 1e-12);
  EXPECT_TRUE(fits->T_board_base.isApprox(truth(), 1e-9));
}

TEST(CalibrationFit, CoplanarCornersLeaveTheAffineFitSingularAndTheRigidOneIsUsed) {
  const auto fits = fitCalibration(pairsFor(Eigen::Affine3d(truth().matrix()), true));
  ASSERT_TRUE(fits) << fits.error().message;
  EXPECT_FALSE(std::isfinite(fits->affine.condition) && fits->affine.condition < kMaxAffineCondition);
  EXPECT_EQ(fits->chosen, "rigid");
  EXPECT_TRUE(fits->T_board_base.isApprox(truth(), 1e-9));
}

TEST(CalibrationFit, ADeviceThatMeasuresTwoPercentLongIsSeenByTheSimilarityFit) {
  Eigen::Affine3d T_board_base(truth().matrix());
  T_board_base.linear() /= 1.02;  // the device reads 2 % too far: board = R * base / 1.02
  const auto fits = fitCalibration(pairsFor(T_board_base, false));
  ASSERT_TRUE(fits);
  EXPECT_NEAR(fits->similarity.scale, 1 / 1.02, 1e-9);
  EXPECT_LT(fits->similarity.rmsMm, 1e-9);
  EXPECT_GT(fits->rigid.rmsMm, 0.5);  // a rigid transform cannot absorb a scale
}

TEST(CalibrationFit, NoisyPairsStayCloseAndResidualsAreReportedPerPoint) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.0005 / std::sqrt(3.0));  // 0.5 mm averaged over 3 samples
  auto pairs = pairsFor(Eigen::Affine3d(truth().matrix()), false);
  for (PointPair& p : pairs) p.base += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const auto fits = fitCalibration(pairs);
  ASSERT_TRUE(fits);
  const Eigen::Isometry3d error = truth().inverse() * fits->T_board_base;
  EXPECT_LT(error.translation().norm(), 0.001);
  EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle() * 180 / std::numbers::pi, 0.3);
  double sum = 0;
  for (double r : fits->rigid.residualMm) sum += r * r;
  EXPECT_NEAR(std::sqrt(sum / 18), fits->rigid.rmsMm, 1e-12);
  EXPECT_GT(fits->rigid.maxMm, 0);
}

TEST(CalibrationFit, TooFewOrCollinearPointsAreAnError) {
  auto pairs = pairsFor(Eigen::Affine3d(truth().matrix()), true);
  pairs.resize(2);
  auto two = fitCalibration(pairs);
  ASSERT_FALSE(two);
  EXPECT_NE(two.error().message.find("at least 3"), std::string::npos);
  std::vector<PointPair> line;
  for (double x : {0.1, 0.2, 0.3, 0.4}) line.push_back({{x, 0, 0}, {x, 0, 0}});
  auto collinear = fitCalibration(line);
  ASSERT_FALSE(collinear);
  EXPECT_NE(collinear.error().message.find("one line"), std::string::npos);
}

TEST(CalibrationFit, NearestRigidOfAScaledRotationIsTheRotation) {
  Eigen::Affine3d T(truth().matrix());
  T.linear() *= 1.05;
  const Eigen::Isometry3d rigid = nearestRigid(T);
  EXPECT_TRUE(rigid.linear().isApprox(truth().linear(), 1e-12));
  EXPECT_TRUE(rigid.translation().isApprox(truth().translation()));
}

HapticState at(const Eigen::Vector3d& tip, std::uint32_t buttons) {
  HapticState s;
  s.T_base_tip.translation() = tip;
  s.buttons = buttons;
  return s;
}

TEST(CalibrationSession, SamplesOnEdgesAveragesAndSkipsPointsWithoutSamples) {
  std::vector<CalibrationPoint> points = {{"a", {0, 0, 0}, {}, false}, {"b", {1, 0, 0}, {}, false}, {"c", {0, 1, 0}, {}, false}};
  CalibrationSession s(points, SessionSettings{});
  using E = CalibrationSession::Event;
  EXPECT_EQ(s.update(at({9, 9, 9}, 1)), E::None);  // held at the start: not a press
  EXPECT_EQ(s.update(at({0, 0, 0}, 0)), E::None);
  EXPECT_EQ(s.update(at({0.1, 0, 0}, 1)), E::Sampled);
  EXPECT_EQ(s.update(at({0.2, 0, 0}, 1)), E::None);  // still held
  EXPECT_EQ(s.update(at({0.3, 0, 0}, 0)), E::None);
  EXPECT_EQ(s.update(at({0.3, 0, 0}, 1)), E::Sampled);
  EXPECT_EQ(s.update(at({0.3, 0, 0}, 2)), E::Advanced);  // button 2: next
  EXPECT_EQ(s.currentIndex(), 1u);
  EXPECT_EQ(s.update(at({0, 0, 0}, 0)), E::None);
  EXPECT_EQ(s.update(at({0, 0, 0}, 2)), E::Skipped);  // no sample: unreachable
  EXPECT_EQ(s.update(at({5, 5, 5}, 0)), E::None);
  EXPECT_EQ(s.update(at({5, 5, 5}, 1)), E::Sampled);
  EXPECT_EQ(s.update(at({5, 5, 5}, 3)), E::Finished);
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.update(at({5, 5, 5}, 0)), E::None);
  ASSERT_TRUE(s.points()[1].skipped);
  const auto pairs = s.pairs();
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_TRUE(pairs[0].base.isApprox(Eigen::Vector3d(0.2, 0, 0)));  // the mean of 0.1 and 0.3
  EXPECT_EQ(pairs[1].board, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(s.sampleCount(), 3);
}

TEST(CalibrationSession, MovesOnByItselfAfterTheSamplesAsked) {
  CalibrationSession s({{"a", {}, {}, false}, {"b", {}, {}, false}}, SessionSettings{1, 2, 2});
  using E = CalibrationSession::Event;
  s.update(at({}, 0));
  EXPECT_EQ(s.update(at({}, 1)), E::Sampled);
  s.update(at({}, 0));
  EXPECT_EQ(s.update(at({}, 1)), E::Advanced);
  EXPECT_EQ(s.currentIndex(), 1u);
}

TEST(CalibrationSession, TheBoardGivesEveryTagCorner) {
  auto board = product::Board::parse(*config::parseYaml(
      "family: tag36h11\ntags: [{id: 4, size: 0.04, position: [0.1, 0.2, 0.0], rpy_deg: [0, 0, 0]}]", "b.yaml"));
  ASSERT_TRUE(board) << board.error().message;
  const auto corners = boardCorners(*board);
  ASSERT_EQ(corners.size(), 4u);
  EXPECT_EQ(corners[2].name, "tag 4 corner 2");
  EXPECT_TRUE(corners[2].board.isApprox(Eigen::Vector3d(0.12, 0.22, 0)));
}

}  // namespace
}  // namespace imp::haptics
