#pragma once
// What a simulated frame really shows. Real cameras attach none (StereoFrame::truth
// is null); tests and benchmarks compare the pipeline's answers with it.
//
// Frames: the board frame is the desk's (z up). A tag's own frame has x right,
// y up (as its bitmap is seen), z out of the tag towards the viewer; its corners
// are listed in AprilTag's order: bottom-left, bottom-right, top-right, top-left
// of the bitmap - (-s/2,-s/2), (s/2,-s/2), (s/2,s/2), (-s/2,s/2) in the tag frame.
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "hal/haptic_device.hpp"
#include "hal/image.hpp"

namespace imp {

struct TagTruth {
  int id = 0;
  std::array<Eigen::Vector2d, 4> cornersPx;  // distorted pixel coordinates
  bool inView = false;   // all four corners inside the image and in front of the camera
  bool occluded = false; // the prototype or the hand covers (or nearly touches) a corner
  double sidePx = 0;     // longest projected edge, for "tags that span >= N px"
};

struct EyeTruth {
  Eigen::Isometry3d T_cam_board = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_cam_prototype = Eigen::Isometry3d::Identity();
  std::vector<TagTruth> tags;  // every tag of the scene, in scene order
  bool fingertipInView = false;
  Eigen::Vector2d fingertipPx = Eigen::Vector2d::Zero();
  double fingertipDepthM = 0;  // z of the fingertip in this camera's frame
  ImageView handMask;          // Gray8, 255 where the hand is visible
  // The haptic device as this eye sees it (scenario.haptic.base set; else empty): Gray8,
  // 255 where the device covers at least half the pixel and nothing is in front of it.
  ImageView deviceMask;
  // The same view rendered without the device and the glove holding it (scenario
  // `haptic.grip`), same noise, Bgr8, only when the camera's `truth_background` is on: what
  // camouflage is scored against - the device erased, and where the hand was seen before
  // it is moved by S. Outside the device and hand masks grown by 4 px (their half-covered
  // edges, the anti-aliasing, the 0.6 px blur and the lens resampling) it equals the frame
  // pixel for pixel.
  ImageView background;
};

struct FrameTruth {
  double simTimeS = 0;
  EyeTruth left;
  EyeTruth right;
  Eigen::Vector3d fingertipBoard = Eigen::Vector3d::Zero();
  std::string hoveredControl;  // id of the control the left-eye ray through the fingertip hits; empty if none
  // The simulated haptic arm drawn in this frame, at its state at simTimeS.
  bool devicePresent = false;
  std::array<double, kMaxHapticJoints> deviceJoints{};  // radians, as HapticState::jointAngles
  Eigen::Isometry3d T_board_deviceBase = Eigen::Isometry3d::Identity();
};

}  // namespace imp
