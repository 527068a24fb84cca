#pragma once
// Drawing primitives of the simulated camera's supersampled pinhole canvas, in camera
// coordinates: convex polygons cut at the near plane, textured rectangles (an exact
// homography per rectangle, so a plane's texture lands where a real camera would see
// it) and capsules. Each can also stamp a label into a mask canvas (the device
// silhouette): 255 for the device, 0 for whatever is drawn over it.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <span>
#include <vector>

namespace imp::sim {

// Sub-pixel precision of the polygon vertices handed to OpenCV.
inline constexpr int kCanvasShiftBits = 4;

// The canvas point in OpenCV's fixed-point form.
cv::Point canvasFixed(const cv::Point2d& p);

// A capsule's 2-D outline (two discs and the quad between them), radii in pixels.
void fillCapsule2d(cv::Mat& img, const cv::Point2d& pa, const cv::Point2d& pb, double ra, double rb,
                   const cv::Scalar& colour, int lineType);

class CanvasPainter {
 public:
  // `label` may be null (no mask is stamped). Both mats stay owned by the caller.
  CanvasPainter(const Eigen::Matrix3d& canvasK, double nearM, cv::Mat& bgr, cv::Mat* label);

  // What the following draws stamp into the label canvas.
  void setLabel(int value) { labelValue_ = value; }

  // A convex polygon (camera frame), cut where it passes behind the near plane.
  void polygon(std::span<const Eigen::Vector3d> points, const cv::Scalar& colour);
  // The rectangle [0, size.x] x [0, size.y] of its frame's xy plane, seen only from its
  // +z side, filled with `texture` (BGR, row 0 along y = size.y) times `gain`.
  void texturedRect(const Eigen::Isometry3d& T_cam_rect, const Eigen::Vector2d& size, const cv::Mat& texture,
                    double gain);
  // The same rectangle in one colour.
  void flatRect(const Eigen::Isometry3d& T_cam_rect, const Eigen::Vector2d& size, const cv::Scalar& colour);
  // A capsule from a to b (camera frame), its ends cut back to the near plane.
  void capsule(Eigen::Vector3d a, Eigen::Vector3d b, double radius, const cv::Scalar& colour);

  cv::Point2d project(const Eigen::Vector3d& p) const;

 private:
  // The visible part of a polygon, in canvas fixed-point coordinates; empty if none.
  bool clipAndProject(std::span<const Eigen::Vector3d> points, std::vector<cv::Point>& out);

  Eigen::Matrix3d K_;
  double nearM_;
  cv::Mat& bgr_;
  cv::Mat* label_;
  int labelValue_ = 0;
  std::vector<Eigen::Vector3d> clipped_, scratch_;
  std::vector<cv::Point> fixed_;
  cv::Mat warped_, region_;
};

}  // namespace imp::sim
