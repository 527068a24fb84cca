#include "runtime/vhmr/capsule_raster.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "runtime/core/lens_model.hpp"

namespace imp::vhmr {
namespace {

constexpr int kShift = 4;  // sub-pixel bits handed to OpenCV
constexpr double kScale = 1 << kShift;
// A disc's outline as a polygon round it (not inside it): the vertices at r / cos(pi / n),
// so the mask errs on the covering side, the side a removal mask wants.
constexpr int kDiscVertices = 24;
// Pieces of at most this many pixels along the axis: the lens bends a piece's straight
// hull less than a pixel off the true outline at the image edge.
constexpr double kPiecePx = 48;

cv::Point fixedPoint(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x() * kScale)), static_cast<int>(std::lround(p.y() * kScale))};
}

void addDisc(const Eigen::Vector2d& centre, double radiusPx, std::vector<cv::Point>& outline) {
  const double r = radiusPx / std::cos(M_PI / kDiscVertices);
  for (int k = 0; k < kDiscVertices; ++k) {
    const double t = 2 * M_PI * k / kDiscVertices;
    outline.push_back(fixedPoint(centre + r * Eigen::Vector2d(std::cos(t), std::sin(t))));
  }
}

}  // namespace

void CapsuleRaster::touch(const cv::Rect& fixed, const cv::Mat& mask) const {
  const int pad = 2 + marginPx_;
  const cv::Rect r((fixed.x >> kShift) - pad, (fixed.y >> kShift) - pad, (fixed.width >> kShift) + 2 * pad + 2,
                   (fixed.height >> kShift) + 2 * pad + 2);
  const cv::Rect clipped = r & cv::Rect(0, 0, mask.cols, mask.rows);
  if (clipped.empty()) return;
  touched_ = touched_.empty() ? clipped : (touched_ | clipped);
}

void CapsuleRaster::piece(cv::Mat& mask, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radiusM,
                          int value) const {
  outline_.clear();
  for (const Eigen::Vector3d* c : {&a, &b}) {
    const Eigen::Vector2d px = calibration::projectDistorted(intr_, *c);
    if (!std::isfinite(px.x()) || !std::isfinite(px.y())) return;
    addDisc(px, intr_.K(0, 0) * radiusM / c->z() + marginPx_, outline_);
  }
  fillHull(mask, value);
}

void CapsuleRaster::capsule(cv::Mat& mask, const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radiusM,
                            int value) const {
  Eigen::Vector3d a = from, b = to;
  if (a.z() < nearM_ && b.z() < nearM_) return;
  if (a.z() < nearM_ || b.z() < nearM_) {  // the part in front of the near plane
    Eigen::Vector3d& behind = a.z() < nearM_ ? a : b;
    const Eigen::Vector3d& front = a.z() < nearM_ ? b : a;
    behind = front + (behind - front) * ((front.z() - nearM_) / (front.z() - behind.z()));
  }
  const double lengthPx = intr_.K(0, 0) * (b - a).norm() / std::min(a.z(), b.z());
  const int pieces = std::clamp(static_cast<int>(std::ceil(lengthPx / kPiecePx)), 1, 16);
  for (int i = 0; i < pieces; ++i)
    piece(mask, a + (b - a) * (static_cast<double>(i) / pieces), a + (b - a) * (static_cast<double>(i + 1) / pieces),
          radiusM, value);
}

void CapsuleRaster::box(cv::Mat& mask, const Eigen::Isometry3d& T_cam_box, const Eigen::Vector3d& size,
                        int value) const {
  outline_.clear();
  // Each corner as a disc of the margin's radius (a point when none): their hull is the
  // box's outline grown by the margin.
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d local((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                                i & 4 ? size.z() : 0.0);
    const Eigen::Vector3d c = T_cam_box * local;
    if (c.z() < nearM_) return;  // a box cut by the near plane: too close to matter for a desk device
    const Eigen::Vector2d px = calibration::projectDistorted(intr_, c);
    if (marginPx_ > 0) addDisc(px, marginPx_, outline_);
    else outline_.push_back(fixedPoint(px));
  }
  fillHull(mask, value);
}

void CapsuleRaster::fillHull(cv::Mat& mask, int value) const {
  cv::convexHull(outline_, hull_);
  cv::fillConvexPoly(mask, hull_, cv::Scalar(value), cv::LINE_8, kShift);
  touch(cv::boundingRect(hull_), mask);
}

}  // namespace imp::vhmr
