// The AR guidance of the haptic calibration (§6.3.2): the asked-for corner is a red ring
// that blinks around a steady cross-hair, at the corner's projection through the
// tracked pose; done points are green, skipped ones grey; an untracked board draws no
// mark. On the simulated calibration rig the ring lands on the corner's true projection.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "runtime/core/image_mat.hpp"
#include "runtime/core/lens_model.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/core/run_config.hpp"
#include "runtime/pipeline/calibration_guide.hpp"
#include "runtime/pipeline/run_config_stages.hpp"
#include "tests/sim_rig.hpp"
#include "tests/test_config.hpp"

#include "hal/ground_truth.hpp"

namespace imp::test {
namespace {

using pipeline::GuideScene;

CameraIntrinsics pinhole() {
  CameraIntrinsics k;
  k.width = 320;
  k.height = 240;
  k.K << 400, 0, 160, 0, 400, 120, 0, 0, 1;
  return k;
}

// Pixels of pure guide red (anti-aliased edges included), and their centroid.
cv::Mat redMask(const cv::Mat& bgr) {
  cv::Mat mask;
  cv::inRange(bgr, cv::Scalar(0, 0, 180), cv::Scalar(70, 70, 255), mask);
  return mask;
}

Eigen::Vector2d centroid(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  return m.m00 > 0 ? Eigen::Vector2d(m.m10 / m.m00, m.m01 / m.m00) : Eigen::Vector2d(-1, -1);
}

std::vector<haptics::CalibrationPoint> twoPoints() {
  // At 0.5 m in front of the camera: (0, 0) and 5 cm to the right, i.e. pixels (160, 120) and (200, 120).
  return {{"a", {0, 0, 0}, {Eigen::Vector3d::Zero()}, false}, {"b", {0.05, 0, 0}, {}, false}};
}

const Eigen::Isometry3d kBoardAtHalfMetre(Eigen::Translation3d(0, 0, 0.5));

TEST(CalibrationGuide, TheRingBlinksTwiceASecondLitForMostOfEachPeriod) {
  EXPECT_TRUE(pipeline::ringLit(0.0, 2));
  EXPECT_TRUE(pipeline::ringLit(0.25, 2));
  EXPECT_FALSE(pipeline::ringLit(0.35, 2));
  EXPECT_TRUE(pipeline::ringLit(0.55, 2));
  EXPECT_TRUE(pipeline::ringLit(0.35, 0));  // no flashing: always lit
}

TEST(CalibrationGuide, TheAskedCornerIsARedRingOfTheConfiguredSizeAroundItsProjection) {
  const std::vector<haptics::CalibrationPoint> points = twoPoints();
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  pipeline::drawCalibrationGuide(img, pinhole(), kBoardAtHalfMetre, true, GuideScene{points, 1, 0.0});
  cv::Mat red = redMask(img);
  red(cv::Rect(0, 0, 320, 26)).setTo(0);  // not the caption bar
  const Eigen::Vector2d c = centroid(red);
  EXPECT_NEAR(c.x(), 200, 0.5);
  EXPECT_NEAR(c.y(), 120, 0.5);
  // 8 mm at 0.5 m with f = 400 px is 6.4 px, under the 9 px floor: the ring is at 9 px.
  EXPECT_GT(red.at<std::uint8_t>(120, 209), 0);
  EXPECT_GT(red.at<std::uint8_t>(111, 200), 0);
  EXPECT_EQ(red.at<std::uint8_t>(120, 215), 0);
  // The point before it was sampled: a green dot, not red.
  const cv::Vec3b done = img.at<cv::Vec3b>(120, 160);
  EXPECT_GT(done[1], 180);
  EXPECT_LT(done[2], 100);
}

TEST(CalibrationGuide, OffPhaseLeavesOnlyTheCrossHair) {
  const std::vector<haptics::CalibrationPoint> points = twoPoints();
  cv::Mat lit(240, 320, CV_8UC3, cv::Scalar(90, 90, 90)), dark = lit.clone();
  pipeline::drawCalibrationGuide(lit, pinhole(), kBoardAtHalfMetre, true, GuideScene{points, 1, 0.1});
  pipeline::drawCalibrationGuide(dark, pinhole(), kBoardAtHalfMetre, true, GuideScene{points, 1, 0.4});
  EXPECT_EQ(redMask(dark).at<std::uint8_t>(120, 209), 0);
  EXPECT_GT(redMask(dark).at<std::uint8_t>(120, 203), 0);  // the cross-hair's arm
  EXPECT_GT(cv::countNonZero(redMask(lit)), 3 * cv::countNonZero(redMask(dark)));
}

TEST(CalibrationGuide, SkippedPointsAreGreyAndAnUntrackedBoardGetsNoMarks) {
  std::vector<haptics::CalibrationPoint> points = twoPoints();
  points[0].samples.clear();
  points[0].skipped = true;
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  pipeline::drawCalibrationGuide(img, pinhole(), kBoardAtHalfMetre, true, GuideScene{points, 1, 0.0});
  const cv::Vec3b skipped = img.at<cv::Vec3b>(120, 160);
  EXPECT_GT(skipped[0], 120);
  EXPECT_NEAR(skipped[0], skipped[2], 10);  // grey, not green
  cv::Mat lost(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  pipeline::drawCalibrationGuide(lost, pinhole(), kBoardAtHalfMetre, false, GuideScene{points, 1, 0.0});
  EXPECT_EQ(cv::countNonZero(redMask(lost)), 0);
  EXPECT_EQ(lost.at<cv::Vec3b>(120, 160), cv::Vec3b(90, 90, 90));
}

// The simulated calibration rig: the ring drawn through the tracked pose falls on the
// asked corner's true projection (ground truth read here only, to score).
TEST(CalibrationGuide, OnTheSimRigTheRingIsOnTheCornersTrueProjection) {
  auto config = config::loadYaml(configPath("sim/haptic-calibration.yaml"));
  ASSERT_TRUE(config) << config.error().message;
  ASSERT_TRUE(config::useNullDisplay(*config));  // the camera is what the guide reads
  auto product = pipeline::loadProduct(*config);
  ASSERT_TRUE(product && (*product)->board);
  auto rig = test::openSimRig(*config, *product, ::testing::TempDir() + "/calibration_guide");
  ASSERT_TRUE(rig) << rig.error().message;
  ASSERT_TRUE(rig->camera->start());
  auto detect = tracking::DetectStage::create({});
  ASSERT_TRUE(detect);
  pipeline::CalibrationGuide guide(*(*product)->board, rig->camera->calibration(), {}, std::move(*detect));
  const std::vector<haptics::CalibrationPoint> points = haptics::boardCorners(*(*product)->board);
  for (std::size_t asked : {std::size_t{0}, std::size_t{9}}) {
    auto lease = rig->camera->acquire(2'000'000'000);
    ASSERT_TRUE(lease) << lease.error().message;
    ASSERT_NE((*lease)->truth, nullptr);
    const auto eyes = guide.process(**lease, GuideScene{points, asked, 0.0});
    ASSERT_TRUE(guide.lastPose());
    for (int e = 0; e < 2; ++e) {
      const EyeTruth& truth = e == 0 ? (*lease)->truth->left : (*lease)->truth->right;
      const CameraIntrinsics& intr = e == 0 ? rig->camera->calibration().left : rig->camera->calibration().right;
      const Eigen::Vector2d expected = calibration::projectDistorted(intr, truth.T_cam_board * points[asked].board);
      cv::Mat red = redMask(toMat(eyes[static_cast<std::size_t>(e)]));
      red(cv::Rect(0, 0, red.cols, 26)).setTo(0);
      const Eigen::Vector2d c = centroid(red);
      EXPECT_LT((c - expected).norm(), 1.5) << "eye " << e << " point " << asked << " at " << c.transpose()
                                            << ", true " << expected.transpose();
    }
  }
  EXPECT_EQ(guide.trackedFrames(), 2u);
  EXPECT_TRUE(rig->camera->stop());
}

}  // namespace
}  // namespace imp::test
