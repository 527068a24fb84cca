#include "runtime/vhmr/capsule_raster.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "runtime/core/lens_model.hpp"

namespace imp::vhmr {
namespace {

constexpr int kShift = 4;  // sub-pixel bits handed to OpenCV
constexpr double kScale = 1 << kShift;

cv::Point fixedPoint(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x() * kScale)), static_cast<int>(std::lround(p.y() * kScale))};
}

}  // namespace

bool CapsuleRaster::disc(cv::Mat& mask, const Eigen::Vector3d& c, double radiusM, int value) const {
  if (c.z() < nearM_) return false;
  const Eigen::Vector2d px = calibration::projectDistorted(intr_, c);
  const double rPx = intr_.K(0, 0) * radiusM / c.z();
  if (!std::isfinite(px.x()) || !std::isfinite(px.y())) return false;
  cv::circle(mask, fixedPoint(px), static_cast<int>(std::lround(rPx * kScale)), cv::Scalar(value), cv::FILLED,
             cv::LINE_8, kShift);
  const int r = static_cast<int>(std::ceil(rPx)) + 1;  // OpenCV fills out to about r + 1/2
  touch({static_cast<int>(std::floor(px.x())) - r, static_cast<int>(std::floor(px.y())) - r, 2 * r + 2, 2 * r + 2}, mask);
  return true;
}

void CapsuleRaster::touch(const cv::Rect& r, const cv::Mat& mask) const {
  const cv::Rect clipped = r & cv::Rect(0, 0, mask.cols, mask.rows);
  if (clipped.empty()) return;
  touched_ = touched_.empty() ? clipped : (touched_ | clipped);
}

// Discs a third of a radius apart (in pixels at the nearer end) leave no scallops wider
// than a few percent of the radius; capped so a capsule along the view ray stays cheap.
void CapsuleRaster::capsule(cv::Mat& mask, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radiusM,
                            int value) const {
  const double nearZ = std::max(nearM_, std::min(a.z(), b.z()));
  const double lengthM = (b - a).norm();
  const double stepM = std::max(radiusM / 3.0, 1e-4);
  const int lengthPx = static_cast<int>(intr_.K(0, 0) * lengthM / nearZ);
  const int steps = std::clamp(static_cast<int>(std::ceil(lengthM / stepM)), 1, std::max(8, lengthPx));
  for (int i = 0; i <= steps; ++i) disc(mask, a + (b - a) * (static_cast<double>(i) / steps), radiusM, value);
}

void CapsuleRaster::box(cv::Mat& mask, const Eigen::Isometry3d& T_cam_box, const Eigen::Vector3d& size,
                        int value) const {
  std::vector<cv::Point> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d local((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                                i & 4 ? size.z() : 0.0);
    const Eigen::Vector3d c = T_cam_box * local;
    if (c.z() < nearM_) return;  // a box cut by the near plane: too close to matter for a desk device
    corners.push_back(fixedPoint(calibration::projectDistorted(intr_, c)));
  }
  std::vector<cv::Point> hull;
  cv::convexHull(corners, hull);
  cv::fillConvexPoly(mask, hull, cv::Scalar(value), cv::LINE_8, kShift);
  const cv::Rect r = cv::boundingRect(hull);  // fixed point
  touch({(r.x >> kShift) - 1, (r.y >> kShift) - 1, (r.width >> kShift) + 3, (r.height >> kShift) + 3}, mask);
}

}  // namespace imp::vhmr
