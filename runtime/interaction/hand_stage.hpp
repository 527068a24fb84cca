#pragma once
// The hand's part of one stereo frame: key-colour mask and fingertip per eye, then
// the left eye's fingertip ray cast through the prototype pose to the control it
// points at. Published per frame for the compositor (mask, tip, hovered control).
// Holds pooled mask buffers and the segmenter's table; no devices.
#include <memory>

#include "hal/stereo_camera.hpp"
#include "runtime/interaction/pose_source.hpp"
#include "runtime/interaction/ray_caster.hpp"
#include "runtime/vision/fingertip_finder.hpp"
#include "runtime/vision/hsi_segmenter.hpp"

namespace imp::interaction {

struct HandSettings {
  vision::KeyColorParams segmentation;
  vision::FingertipParams fingertip;
  // Reads a run config's `vision` section: `segmentation` (required) and `fingertip`.
  static Result<HandSettings> parse(const ParamNode& vision);
};

struct EyeHand {
  ImageView mask;  // Gray8, 255 = hand; valid until the next process()
  vision::Fingertip tip;
};

struct HandOutput {
  EyeHand eyes[2];
  // Both tips triangulated (midpoint of the two rays), left camera frame, metres.
  bool tip3dFound = false;
  Eigen::Vector3d tipLeftCam = Eigen::Vector3d::Zero();
  bool poseKnown = false;
  RayHit hit;  // hit.control: the hovered (enabled) control, or null
};

// The point nearest to both rays through the left and right pixels (x_R = R x_L + T);
// nothing when the rays are parallel or meet behind the cameras.
std::optional<Eigen::Vector3d> triangulate(const StereoCalibration& calibration, const Eigen::Vector2d& leftPx,
                                           const Eigen::Vector2d& rightPx);

class HandStage {
 public:
  HandStage(const HandSettings& settings, const product::Prototype& model, const StereoCalibration& calibration,
            PoseSource& poses);
  // Runs both eyes; the returned reference stays valid until the next call.
  Result<std::reference_wrapper<const HandOutput>> process(const StereoFrame& frame);
  const vision::HsiSegmenter& segmenter() const { return segmenter_; }

 private:
  vision::HsiSegmenter segmenter_;
  vision::FingertipFinder finders_[2];
  vision::FingertipParams fingertip_;  // as configured: finders_ carry the current k
  RayCaster caster_;
  StereoCalibration calibration_;
  PoseSource& poses_;
  std::vector<std::uint8_t> masks_[2];
  HandOutput out_;
};

}  // namespace imp::interaction
