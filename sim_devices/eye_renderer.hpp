#pragma once
// Renders one eye of the simulated HMD camera with real projection: the scene is
// drawn on a supersampled pinhole canvas (exact homographies for the tags,
// sub-pixel polygons for the prototype, capsules for the gloved hand), averaged
// down, blurred, warped through the lens distortion, exposed and given sensor
// noise. Ground truth (tag corners, fingertip, hand mask) comes from the same
// geometry, projected with the same distortion model.
#include <opencv2/core.hpp>

#include <map>

#include "hal/ground_truth.hpp"
#include "hal/stereo_camera.hpp"
#include "sim_devices/scene.hpp"

namespace imp::sim {

struct RenderSettings {
  int supersample = 2;
  double blurSigma = 0.0;   // px, Gaussian
  double noiseSigma = 0.0;  // grey levels, Gaussian per pixel and channel
  double exposure = 1.0;    // gain on the rendered radiance
};

class EyeRenderer {
 public:
  EyeRenderer(const Scene& scene, const CameraIntrinsics& intrinsics, const RenderSettings& settings);

  // Draws the view from T_world_cam (world = board frame) at scene time t into
  // `bgr` (CV_8UC3) and `mask` (CV_8U, 255 = hand), both of the intrinsics' size.
  void render(double t, const Eigen::Isometry3d& T_world_cam, cv::Mat& bgr, cv::Mat& mask,
              EyeTruth& truth, cv::RNG& rng);

 private:
  struct Canvas;
  void buildDistortionMap();
  void drawScene(double t, const Eigen::Isometry3d& T_cam_world, Canvas& canvas) const;
  void drawTag(const SceneTag& tag, const Eigen::Isometry3d& T_cam_world, cv::Mat& canvas) const;
  void drawPrototype(const Eigen::Isometry3d& T_cam_world, cv::Mat& canvas) const;
  void drawChessboard(const Eigen::Isometry3d& T_cam_world, cv::Mat& canvas) const;
  void drawHand(double t, const Eigen::Isometry3d& T_cam_world, Canvas& canvas) const;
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
  cv::Mat canvasBgr_, canvasMask_, idealBgr_, idealMask_, noise_;
};

}  // namespace imp::sim
