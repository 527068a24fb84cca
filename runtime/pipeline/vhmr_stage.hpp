#pragma once
// The visuo-haptic stage of the frame loop (dissertation 6.5, 6.6): the captured
// background loaded into the IBR once, a latest-value slot the haptic side publishes
// its HapticSample into (joint angles, tool pose, S) at its own rate, and per frame the
// masks of both eyes at the tracked pose, handed to the compositor as VhmrEyes. Whether
// a frame gets them is the loop's degrade policy's call: without them it is plain video.
#include <array>
#include <memory>
#include <optional>

#include "runtime/core/eye_pair.hpp"
#include "runtime/core/triple_buffer.hpp"
#include "runtime/ibr/ibr_renderer.hpp"
#include "runtime/render/compositor.hpp"
#include "runtime/vhmr/eye_masks.hpp"
#include "runtime/vhmr/vhmr_settings.hpp"
#include "runtime/vision/hsi_segmenter.hpp"

namespace imp::pipeline {

class VhmrStage {
 public:
  // Loads `settings.dataset` into an IBR on the compositor's context (current) and
  // enables the compositor's VHMR passes; `compositor` must outlive the stage's use.
  static Result<std::unique_ptr<VhmrStage>> create(const vhmr::VhmrSettings& settings,
                                                   const StereoCalibration& calibration, render::Compositor& compositor);

  // The haptic side's end: fill back(), publish(). One writer thread.
  TripleBuffer<vhmr::HapticSample>& hapticSlot() { return slot_; }

  // With no hand stage in the loop, the stage segments mask H from the camera images itself.
  void segmentHands(const vision::KeyColorParams& key) { segmenter_.emplace(key); }

  // Both eyes' masks at the tracked pose, with the hand masks H (either may be empty:
  // then segmented from `cameras` where segmentHands() was called), from the newest
  // published sample; the eyes on two cores. False: no sample yet (nothing to erase or draw).
  bool prepare(const Eigen::Isometry3d& T_camL_board, const std::array<ImageView, 2>& hands,
               const std::array<ImageView, 2>& cameras);
  bool handSeen() const { return handSeen_; }  // the last prepare()'s H had hand pixels
  const render::VhmrEye* eye(int e) const { return &eyes_[e]; }
  std::size_t images() const { return images_; }

 private:
  VhmrStage(const vhmr::VhmrSettings& s, const StereoCalibration& c) : calibration_(c), masker_(s.device, s.tool, s.handMarginPx) {}

  cv::Mat handOf(int e, const ImageView& hand, const ImageView& camera);

  StereoCalibration calibration_;
  vhmr::EyeMasker masker_;
  std::unique_ptr<ibr::IbrRenderer> ibr_;
  TripleBuffer<vhmr::HapticSample> slot_;
  std::array<vhmr::EyeMasks, 2> masks_;
  std::array<cv::Mat, 2> hands_, ownHands_;
  std::optional<vision::HsiSegmenter> segmenter_;
  bool handSeen_ = false;
  std::array<render::VhmrEye, 2> eyes_;
  std::size_t images_ = 0;
  EyePair eyePair_;
};

}  // namespace imp::pipeline
