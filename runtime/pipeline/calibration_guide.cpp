#include "runtime/pipeline/calibration_guide.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "runtime/core/image_mat.hpp"
#include "runtime/core/lens_model.hpp"

namespace imp::pipeline {
namespace {

const cv::Scalar kRed(0, 0, 255), kGreen(60, 220, 60), kGrey(150, 150, 150), kWhite(255, 255, 255);
constexpr double kMinDepthM = 0.05;  // marks closer than this (or behind the camera) are not drawn

cv::Point2d guidePoint(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

void caption(cv::Mat& img, const std::string& s, const cv::Scalar& colour) {
  cv::rectangle(img, cv::Rect(0, 0, img.cols, 26), cv::Scalar(30, 30, 30), cv::FILLED);
  cv::putText(img, s, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
}

std::string captionText(const GuideScene& scene) {
  if (scene.asked >= scene.points.size()) return "haptic calibration: every point done";
  const haptics::CalibrationPoint& p = scene.points[scene.asked];
  char line[200];
  std::snprintf(line, sizeof line, "point %zu/%zu: %s  samples %zu  - tip on the red ring, button 1 samples, button 2 next",
                scene.asked + 1, scene.points.size(), p.name.c_str(), p.samples.size());
  return line;
}

// The asked-for corner: a cross-hair always, the ring around it only while lit.
void drawAsked(cv::Mat& img, const cv::Point2d& c, double radiusPx, bool lit) {
  const double arm = radiusPx * 0.6;
  cv::line(img, c - cv::Point2d(arm, 0), c + cv::Point2d(arm, 0), kRed, 1, cv::LINE_AA);
  cv::line(img, c - cv::Point2d(0, arm), c + cv::Point2d(0, arm), kRed, 1, cv::LINE_AA);
  if (lit) cv::circle(img, c, static_cast<int>(std::lround(radiusPx)), kRed, 3, cv::LINE_AA);
}

void drawDone(cv::Mat& img, const cv::Point2d& c, bool skipped) {
  if (!skipped) {
    cv::circle(img, c, 4, kGreen, cv::FILLED, cv::LINE_AA);
    return;
  }
  cv::line(img, c - cv::Point2d(4, 4), c + cv::Point2d(4, 4), kGrey, 2, cv::LINE_AA);
  cv::line(img, c - cv::Point2d(4, -4), c + cv::Point2d(4, -4), kGrey, 2, cv::LINE_AA);
}

}  // namespace

bool ringLit(double timeS, double flashHz) {
  if (!(flashHz > 0)) return true;
  const double phase = timeS * flashHz - std::floor(timeS * flashHz);
  return phase < 0.6;
}

void drawCalibrationGuide(cv::Mat& img, const CameraIntrinsics& intr, const Eigen::Isometry3d& T_cam_board,
                          bool tracked, const GuideScene& scene, const GuideSettings& settings) {
  if (!tracked) {
    caption(img, "haptic calibration: the board is not in view - look at the calibration jig", kWhite);
    return;
  }
  const double focal = intr.K(0, 0);
  for (std::size_t i = 0; i < scene.points.size(); ++i) {
    const haptics::CalibrationPoint& p = scene.points[i];
    const Eigen::Vector3d inCam = T_cam_board * p.board;
    if (inCam.z() <= kMinDepthM) continue;
    const cv::Point2d c = guidePoint(calibration::projectDistorted(intr, inCam));
    if (i == scene.asked)
      drawAsked(img, c, std::max(settings.minRadiusPx, focal * settings.ringRadiusM / inCam.z()),
                ringLit(scene.timeS, settings.flashHz));
    else if (i < scene.asked)
      drawDone(img, c, p.samples.empty());
  }
  caption(img, captionText(scene), kWhite);
}

CalibrationGuide::CalibrationGuide(const product::Board& board, const StereoCalibration& calibration,
                                   const tracking::TrackingConfig& tracking, tracking::DetectStage detect,
                                   GuideSettings settings)
    : tracker_(std::move(detect), board, calibration, tracking), calibration_(calibration), settings_(settings) {}

std::array<ImageView, 2> CalibrationGuide::process(const StereoFrame& f, const GuideScene& scene) {
  const tracking::TrackingResult* result = tracker_.process(f).result;
  ++frames_;
  const bool tracked = result != nullptr && !result->lost;
  lastPose_.reset();
  if (tracked) ++tracked_, lastPose_ = result->T_camL_board;
  const ImageView* images[2] = {&f.left, &f.right};
  std::array<ImageView, 2> out;
  for (int e = 0; e < 2; ++e) {
    cv::Mat& img = composed_[e];
    if (images[e]->empty())
      img.create(calibration_.left.height, calibration_.left.width, CV_8UC3), img.setTo(cv::Scalar::all(0));
    else
      toMat(*images[e]).copyTo(img);
    const Eigen::Isometry3d T_camL_board = lastPose_.value_or(Eigen::Isometry3d::Identity());
    const Eigen::Isometry3d T_cam_board = e == 0 ? T_camL_board : calibration_.T_camR_camL() * T_camL_board;
    drawCalibrationGuide(img, e == 0 ? calibration_.left : calibration_.right, T_cam_board, tracked, scene, settings_);
    out[e] = toView(img, PixelFormat::Bgr8);
  }
  return out;
}

}  // namespace imp::pipeline
