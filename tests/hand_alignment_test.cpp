// The misalignment figure of `imp bench vhmr` (runtime/bench/hand_alignment.hpp) on
// hand-made masks: a hand exactly moved with the tool scores 0, the shift's miss and the
// segmentation's offset come out in pixels, and a hand cut by the border is cut alike.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "runtime/bench/hand_alignment.hpp"

namespace imp {
namespace {

cv::Mat handAt(const cv::Rect& r, cv::Size size = {100, 100}) {
  cv::Mat m(size, CV_8U, cv::Scalar(0));
  m(r & cv::Rect({0, 0}, size)).setTo(255);
  return m;
}

TEST(HandAlignment, AHandMovedWithItsToolIsAligned) {
  const cv::Mat hand = handAt({40, 40, 20, 20});
  // The virtual handle is drawn 20 px above the physical one; the hand moves by as much.
  const auto a = bench::handAlignment(hand, hand, {0, -20}, {50, 35}, {50, 55});
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->afterPx, 0, 1e-9);
  EXPECT_NEAR(a->beforePx, 20, 1e-9);
}

TEST(HandAlignment, TheShiftsMissAndTheSegmentationsOffsetAreMeasured) {
  const cv::Mat truth = handAt({40, 40, 20, 20});
  const auto short3 = bench::handAlignment(truth, truth, {0, -17}, {50, 35}, {50, 55});
  ASSERT_TRUE(short3);
  EXPECT_NEAR(short3->afterPx, 3, 1e-9);
  const cv::Mat seen = handAt({44, 40, 20, 20});  // found 4 px to the right
  const auto offset = bench::handAlignment(seen, truth, {0, -20}, {50, 35}, {50, 55});
  ASSERT_TRUE(offset);
  EXPECT_NEAR(offset->afterPx, 4, 1e-9);
  EXPECT_NEAR(offset->beforePx, std::hypot(4, 20), 1e-9);
}

TEST(HandAlignment, AHandCutByTheBorderIsComparedOverWhatStaysInTheImage) {
  // The hand runs out of the top; moved up by 10 px, its top 10 rows leave the image.
  const cv::Mat hand = handAt({40, 0, 20, 20});
  const auto a = bench::handAlignment(hand, hand, {0, -10}, {50, 0}, {50, 10});
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->afterPx, 0, 1e-9);
  EXPECT_NEAR(a->beforePx, 10, 1e-9);
}

TEST(HandAlignment, NoHandOrMasksOfTwoSizesGiveNoFigure) {
  const cv::Mat hand = handAt({40, 40, 20, 20}), none = handAt({0, 0, 0, 0});
  EXPECT_FALSE(bench::handAlignment(none, hand, {0, 0}, {0, 0}, {0, 0}));
  EXPECT_FALSE(bench::handAlignment(hand, none, {0, 0}, {0, 0}, {0, 0}));
  EXPECT_FALSE(bench::handAlignment(hand, handAt({40, 40, 20, 20}, {80, 80}), {0, 0}, {0, 0}, {0, 0}));
  EXPECT_FALSE(bench::handAlignment(hand, hand, {0, -200}, {0, 0}, {0, 0})) << "shifted wholly out";
}

}  // namespace
}  // namespace imp
