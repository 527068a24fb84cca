#include "runtime/bench/hand_alignment.hpp"

#include <opencv2/imgproc.hpp>

namespace imp::bench {
namespace {

std::optional<Eigen::Vector2d> centroid(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, /*binaryImage=*/true);
  if (m.m00 <= 0) return std::nullopt;
  return Eigen::Vector2d(m.m10 / m.m00, m.m01 / m.m00);
}

}  // namespace

std::optional<HandAlignment> handAlignment(const cv::Mat& seenHand, const cv::Mat& trueHand, cv::Point shift,
                                           const Eigen::Vector2d& drawnHandlePx, const Eigen::Vector2d& trueHandlePx) {
  if (seenHand.empty() || seenHand.size() != trueHand.size()) return std::nullopt;
  const cv::Rect all(0, 0, seenHand.cols, seenHand.rows);
  const cv::Rect kept = (all - shift) & all;  // pixels whose shifted place is in the image
  if (kept.empty()) return std::nullopt;
  const auto seen = centroid(seenHand(kept)), truth = centroid(trueHand(kept));
  if (!seen || !truth) return std::nullopt;
  const Eigen::Vector2d corner(kept.x, kept.y);  // the centroids are of the sub-images
  const Eigen::Vector2d onTrueHandle = *truth + corner - trueHandlePx;
  const Eigen::Vector2d seenOnDrawn = *seen + corner - drawnHandlePx;
  const Eigen::Vector2d s(shift.x, shift.y);
  return HandAlignment{(seenOnDrawn - onTrueHandle).norm(), (seenOnDrawn + s - onTrueHandle).norm()};
}

}  // namespace imp::bench
