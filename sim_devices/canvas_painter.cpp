#include "sim_devices/canvas_painter.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imp::sim {
namespace {

constexpr double kShiftScale = 1 << kCanvasShiftBits;

}  // namespace

cv::Point canvasFixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * kShiftScale)), static_cast<int>(std::lround(p.y * kShiftScale))};
}

void fillCapsule2d(cv::Mat& img, const cv::Point2d& pa, const cv::Point2d& pb, double ra, double rb,
                   const cv::Scalar& colour, int lineType) {
  cv::circle(img, canvasFixed(pa), static_cast<int>(ra * kShiftScale), colour, cv::FILLED, lineType, kCanvasShiftBits);
  cv::circle(img, canvasFixed(pb), static_cast<int>(rb * kShiftScale), colour, cv::FILLED, lineType, kCanvasShiftBits);
  const cv::Point2d axis = pb - pa;
  const double len = std::hypot(axis.x, axis.y);
  if (len < 1e-6) return;
  const cv::Point2d n(-axis.y / len, axis.x / len);
  const std::vector<cv::Point> quad = {canvasFixed(pa + n * ra), canvasFixed(pb + n * rb), canvasFixed(pb - n * rb),
                                       canvasFixed(pa - n * ra)};
  cv::fillConvexPoly(img, quad, colour, lineType, kCanvasShiftBits);
}

CanvasPainter::CanvasPainter(const Eigen::Matrix3d& canvasK, double nearM, cv::Mat& bgr, cv::Mat* label)
    : K_(canvasK), nearM_(nearM), bgr_(bgr), label_(label) {}

cv::Point2d CanvasPainter::project(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = K_ * p;
  return {q.x() / q.z(), q.y() / q.z()};
}

// Sutherland-Hodgman against z >= near: a plane that runs under the camera (the desk)
// keeps the part in front of it, which still maps by the plane's homography.
bool CanvasPainter::clipAndProject(std::span<const Eigen::Vector3d> points, std::vector<cv::Point>& out) {
  clipped_.clear();
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = points[i];
    const Eigen::Vector3d& b = points[(i + 1) % n];
    const bool ina = a.z() >= nearM_, inb = b.z() >= nearM_;
    if (ina) clipped_.push_back(a);
    if (ina != inb) clipped_.push_back(a + (b - a) * ((nearM_ - a.z()) / (b.z() - a.z())));
  }
  out.clear();
  if (clipped_.size() < 3) return false;
  for (const Eigen::Vector3d& p : clipped_) out.push_back(canvasFixed(project(p)));
  return true;
}

void CanvasPainter::polygon(std::span<const Eigen::Vector3d> points, const cv::Scalar& colour) {
  if (!clipAndProject(points, fixed_)) return;
  cv::fillConvexPoly(bgr_, fixed_, colour, cv::LINE_AA, kCanvasShiftBits);
  if (label_ != nullptr) cv::fillConvexPoly(*label_, fixed_, cv::Scalar(labelValue_), cv::LINE_8, kCanvasShiftBits);
}

void CanvasPainter::flatRect(const Eigen::Isometry3d& T_cam_rect, const Eigen::Vector2d& size,
                             const cv::Scalar& colour) {
  if (T_cam_rect.inverse().translation().z() <= 0) return;  // seen from behind
  scratch_ = {T_cam_rect * Eigen::Vector3d(0, 0, 0), T_cam_rect * Eigen::Vector3d(size.x(), 0, 0),
              T_cam_rect * Eigen::Vector3d(size.x(), size.y(), 0), T_cam_rect * Eigen::Vector3d(0, size.y(), 0)};
  polygon(scratch_, colour);
}

void CanvasPainter::texturedRect(const Eigen::Isometry3d& T_cam_rect, const Eigen::Vector2d& size,
                                 const cv::Mat& texture, double gain) {
  if (T_cam_rect.inverse().translation().z() <= 0) return;
  scratch_ = {T_cam_rect * Eigen::Vector3d(0, 0, 0), T_cam_rect * Eigen::Vector3d(size.x(), 0, 0),
              T_cam_rect * Eigen::Vector3d(size.x(), size.y(), 0), T_cam_rect * Eigen::Vector3d(0, size.y(), 0)};
  if (!clipAndProject(scratch_, fixed_)) return;
  const cv::Rect fixedBox = cv::boundingRect(fixed_);
  cv::Rect roi(static_cast<int>(std::floor(fixedBox.x / kShiftScale)) - 1,
               static_cast<int>(std::floor(fixedBox.y / kShiftScale)) - 1,
               static_cast<int>(std::ceil(fixedBox.width / kShiftScale)) + 3,
               static_cast<int>(std::ceil(fixedBox.height / kShiftScale)) + 3);
  roi &= cv::Rect(0, 0, bgr_.cols, bgr_.rows);
  if (roi.empty()) return;
  const cv::Point offset(roi.x * (1 << kCanvasShiftBits), roi.y * (1 << kCanvasShiftBits));
  for (cv::Point& p : fixed_) p -= offset;
  region_.create(roi.size(), CV_8U);
  region_.setTo(0);
  cv::fillConvexPoly(region_, fixed_, cv::Scalar(255), cv::LINE_8, kCanvasShiftBits);
  // Texture pixel (centres at integers, row 0 at the top edge y = size.y) -> rect -> canvas.
  const double sx = size.x() / texture.cols, sy = size.y() / texture.rows;
  Eigen::Matrix3d A, P, shift;
  A << sx, 0, 0.5 * sx, 0, -sy, size.y() - 0.5 * sy, 0, 0, 1;
  P << T_cam_rect.linear().col(0), T_cam_rect.linear().col(1), T_cam_rect.translation();
  shift << 1, 0, -roi.x, 0, 1, -roi.y, 0, 0, 1;
  const Eigen::Matrix3d H = shift * K_ * P * A;
  cv::Mat Hcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Hcv.at<double>(r, c) = H(r, c);
  cv::warpPerspective(texture, warped_, Hcv, roi.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  if (gain != 1.0) warped_.convertTo(warped_, -1, gain);
  warped_.copyTo(bgr_(roi), region_);
  if (label_ != nullptr) (*label_)(roi).setTo(cv::Scalar(labelValue_), region_);
}

void CanvasPainter::capsule(Eigen::Vector3d a, Eigen::Vector3d b, double radius, const cv::Scalar& colour) {
  if (a.z() < nearM_ && b.z() < nearM_) return;
  if (a.z() < nearM_) a = b + (a - b) * ((b.z() - nearM_) / (b.z() - a.z()));
  if (b.z() < nearM_) b = a + (b - a) * ((a.z() - nearM_) / (a.z() - b.z()));
  const double f = K_(0, 0);
  const cv::Point2d pa = project(a), pb = project(b);
  fillCapsule2d(bgr_, pa, pb, f * radius / a.z(), f * radius / b.z(), colour, cv::LINE_AA);
  if (label_ != nullptr)
    fillCapsule2d(*label_, pa, pb, f * radius / a.z(), f * radius / b.z(), cv::Scalar(labelValue_), cv::LINE_8);
}

}  // namespace imp::sim
