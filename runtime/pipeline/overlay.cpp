#include "runtime/pipeline/overlay.hpp"

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "runtime/core/image_mat.hpp"
#include "runtime/core/lens_model.hpp"

namespace imp::pipeline {
namespace {

cv::Point2d overlayPoint(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

void text(cv::Mat& img, const std::string& s, cv::Point at, const cv::Scalar& colour) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
}

void drawAxes(cv::Mat& img, const OverlayInfo& info) {
  const Eigen::Vector3d origin = info.T_cam_board.translation();
  if (origin.z() <= 0.05) return;
  const cv::Point2d o = overlayPoint(calibration::projectDistorted(*info.intrinsics, origin));
  const cv::Scalar colours[3] = {{40, 40, 255}, {40, 220, 40}, {255, 90, 40}};
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d tip = info.T_cam_board * (0.05 * Eigen::Vector3d::Unit(a));
    if (tip.z() <= 0.05) continue;
    cv::line(img, o, overlayPoint(calibration::projectDistorted(*info.intrinsics, tip)), colours[a], 3, cv::LINE_AA);
  }
}

}  // namespace

void drawOverlay(cv::Mat& img, const OverlayInfo& info) {
  const cv::Scalar green(60, 220, 60), yellow(0, 220, 255), magenta(255, 0, 255), white(255, 255, 255);
  std::size_t tagCount = 0;
  if (info.tags != nullptr) {
    tagCount = info.tags->size();
    for (const auto& d : *info.tags) {
      for (int c = 0; c < 4; ++c)
        cv::line(img, overlayPoint(d.cornersPx[c]), overlayPoint(d.cornersPx[(c + 1) % 4]), green, 2, cv::LINE_AA);
      cv::circle(img, overlayPoint(d.cornersPx[0]), 4, magenta, cv::FILLED, cv::LINE_AA);  // corner 0: order check
      const Eigen::Vector2d centre = (d.cornersPx[0] + d.cornersPx[2]) / 2;
      text(img, std::to_string(d.id), cv::Point(static_cast<int>(centre.x()) - 6, static_cast<int>(centre.y()) + 5), green);
    }
  }
  if (info.tipFound) {
    const cv::Scalar cyan(255, 255, 0);
    cv::circle(img, overlayPoint(info.tipPx), 7, cyan, 2, cv::LINE_AA);
    if (!info.pointedControl.empty())
      text(img, info.pointedControl, overlayPoint(info.tipPx) + cv::Point2d(12, 18), cyan);
  }
  if (info.trackingMode != nullptr && info.intrinsics != nullptr) drawAxes(img, info);
  char status[200];
  std::snprintf(status, sizeof status, "%s  t=%.2f s  tags %zu  %s%s  switch %s  knob %lld", info.eye, info.timeS,
                tagCount, info.trackingMode ? info.trackingMode : "", info.poseHeld ? " (held)" : "",
                info.switchPressed ? "PRESSED" : "open", info.knobCount);
  cv::rectangle(img, cv::Rect(0, 0, img.cols, 24), cv::Scalar(30, 30, 30), cv::FILLED);
  text(img, status, cv::Point(8, 17), info.switchPressed ? yellow : white);
  if (!info.behaviorLine.empty()) {
    cv::rectangle(img, cv::Rect(0, img.rows - 26, 220, 26), cv::Scalar(30, 30, 30), cv::FILLED);
    text(img, "model: " + info.behaviorLine, cv::Point(8, img.rows - 8), cv::Scalar(80, 255, 160));
  }
}

OverlayInfo OverlayStage::eyeInfo(const OverlayInput& in, int e) const {
  OverlayInfo info;
  info.tags = in.detect != nullptr ? in.detect->tags[e] : nullptr;
  info.eye = e == 0 ? "left" : "right";
  info.timeS = in.timeS;
  info.switchPressed = in.switchPressed;
  info.knobCount = in.knobCount;
  if (in.pose != nullptr && in.pose->result != nullptr && in.pose->result->everTracked) {
    info.trackingMode = tracking::toString(in.pose->result->mode);
    info.poseHeld = in.pose->result->lost;
    info.T_cam_board = e == 0 ? in.pose->shown : calibration_.T_camR_camL() * in.pose->shown;
    info.intrinsics = e == 0 ? &calibration_.left : &calibration_.right;
  }
  if (in.hand != nullptr) {
    info.tipFound = in.hand->eyes[e].tip.found;
    info.tipPx = in.hand->eyes[e].tip.px;
    if (e == 0 && in.hand->hit.control != nullptr) info.pointedControl = in.hand->hit.control->id;
  }
  if (in.behaviorLine != nullptr) info.behaviorLine = *in.behaviorLine;
  return info;
}

std::array<ImageView, 2> OverlayStage::process(const OverlayInput& in) {
  const ImageView* images[2] = {&in.frame.left, &in.frame.right};
  std::array<ImageView, 2> out;
  for (int e = 0; e < 2; ++e) {
    cv::Mat& img = composed_[e];
    if (images[e]->empty())  // a gone camera's eye is drawn black, with what is known drawn on it
      img.create(calibration_.left.height, calibration_.left.width, CV_8UC3), img.setTo(cv::Scalar::all(0));
    else
      toMat(*images[e]).copyTo(img);
    drawOverlay(img, eyeInfo(in, e));
    out[e] = toView(img, PixelFormat::Bgr8);
  }
  return out;
}

}  // namespace imp::pipeline
