#pragma once
// How well the drawn hand holds the drawn tool (dissertation 6.6.2), from pixels, for
// `imp bench vhmr`: where the hand sits on the handle in the camera image (the true glove
// mask against the true handle) is how it should sit on the virtual handle in the
// composite. The hand the compositor draws is the segmented mask H moved by the shift; the
// tool is drawn at the tracked virtual pose. So the misalignment is
//   |(centroid(H) + shift - drawn handle) - (centroid(true hand) - true handle)|,
// which holds the segmentation's error, the tracking's, and what a translation of the
// mask by S's projection at the tool misses of the hand's own depth; "before" is the same
// with no shift. Both centroids are taken over the pixels whose shifted place is in the
// image, so that a hand cut by the image border is cut alike on both sides.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

namespace imp::bench {

struct HandAlignment {
  double beforePx = 0;  // the hand drawn where the camera saw it
  double afterPx = 0;   // the hand moved by `shift`
};

// `seenHand` (segmentation) and `trueHand` (the simulator's glove mask): Gray8 of one
// size, non-zero = hand. Handles: the drawn virtual handle and the true physical one,
// pixels. Empty when either mask has no pixel in the compared region.
std::optional<HandAlignment> handAlignment(const cv::Mat& seenHand, const cv::Mat& trueHand, cv::Point shift,
                                           const Eigen::Vector2d& drawnHandlePx, const Eigen::Vector2d& trueHandlePx);

}  // namespace imp::bench
