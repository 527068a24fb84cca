#pragma once
// Renders one eye of the simulated HMD camera with real projection: the scene is
// drawn on a supersampled pinhole canvas (exact homographies for the tags,
// sub-pixel polygons for the prototype, capsules for the gloved hand), averaged
// down, blurred, warped through the lens distortion, exposed and given sensor
// noise. Ground truth (tag corners, fingertip, hand mask, device silhouette) comes from
// the same geometry, projected with the same distortion model; on request the same view
// is drawn again without the haptic device and the glove holding it, with the same noise.
#include <opencv2/core.hpp>

#include <map>

#include "hal/ground_truth.hpp"
#include "hal/stereo_camera.hpp"
#include "sim_devices/canvas_painter.hpp"
#include "sim_devices/room_painter.hpp"
#include "sim_devices/scene.hpp"

namespace imp::sim {

// What one eye's render writes: the image and the hand mask (CV_8UC3, CV_8U, the
// intrinsics' size) and, when not null, the device silhouette (CV_8U, 255 = device;
// needs the scene's arm) and the view without the device (CV_8UC3).
struct EyeTargets {
  cv::Mat& bgr;
  cv::Mat& handMask;
  cv::Mat* deviceMask = nullptr;
  cv::Mat* background = nullptr;
};

struct RenderSettings {
  int supersample = 2;
  double blurSigma = 0.0;   // px, Gaussian
  double noiseSigma = 0.0;  // grey levels, Gaussian per pixel and channel
  double exposure = 1.0;    // gain on the rendered radiance
};

class EyeRenderer {
 public:
  EyeRenderer(const Scene& scene, const CameraIntrinsics& intrinsics, const RenderSettings& settings);

  // Draws the view from T_world_cam (world = board frame) at scene time t, the arm (if
  // the scene has one) posed by `arm` (null: not drawn).
  void render(double t, const Eigen::Isometry3d& T_world_cam, const ArmPose* arm, EyeTargets targets,
              EyeTruth& truth, cv::RNG& rng);

 private:
  struct Canvas;
  void buildDistortionMap();
  void drawBackdrop(const Eigen::Isometry3d& T_cam_world, cv::Mat& canvas) const;
  void drawSolidsAndHand(double t, const Eigen::Isometry3d& T_cam_world, const ArmPose* arm, Canvas& canvas);
  void develop(cv::Mat& out);
  void developMask(const cv::Mat& canvasMask, cv::Mat& out, int borderValue);
  void drawTag(const SceneTag& tag, const Eigen::Isometry3d& T_cam_world, cv::Mat& canvas) const;
  void drawPrototype(const Eigen::Isometry3d& T_cam_world, CanvasPainter& painter, cv::Mat& canvas) const;
  void drawChessboard(const Eigen::Isometry3d& T_cam_world, cv::Mat& canvas) const;
  void drawHand(double t, const Eigen::Isometry3d& T_cam_world, Canvas& canvas) const;
  void drawGrip(const ArmPose& arm, const Eigen::Isometry3d& T_cam_world, Canvas& canvas) const;
  void fillTruth(double t, const Eigen::Isometry3d& T_cam_world, cv::Mat& mask,
                 EyeTruth& truth) const;
  cv::Point2d toCanvas(const Eigen::Vector3d& p_cam) const;

  const Scene& scene_;
  CameraIntrinsics intr_;
  RenderSettings settings_;
  Eigen::Matrix3d canvasK_;  // pinhole camera of the supersampled canvas
  cv::Size idealSize_;       // canvas size / supersample
  cv::Mat mapA_, mapB_;      // remap: output pixel -> ideal image (fixed point), empty if no distortion
  std::map<int, cv::Mat> tagBitmaps_;  // BGR, shaded, upscaled
  int tagBorderCells_ = 1;
  int tagWidthAtBorder_ = 8;
  int tagTotalCells_ = 10;
  cv::Mat canvasBgr_, canvasMask_, canvasDevice_, backdrop_, idealBgr_, idealMask_, noise_;
  std::vector<Solid> solids_;
};

}  // namespace imp::sim
