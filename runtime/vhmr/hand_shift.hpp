#pragma once
// The compensating displacement of the hand (dissertation 6.6.2): the separation vector S
// between the physical tool and its virtual instance, projected onto the image plane by
// projecting its origin and its tip (so the perspective scale of the hand's depth is in
// it), and the hand mask moved by that many pixels.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "hal/stereo_camera.hpp"

namespace imp::vhmr {

// Pixels the hand moves: proj(origin + S) - proj(origin), both camera frame. Zero when
// either end is behind the near plane (no meaningful screen motion).
Eigen::Vector2d projectSeparation(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& originCam,
                                  const Eigen::Vector3d& separationCam, double nearM = 0.02);

// CH: `hand` translated by `shiftPx` (rounded to whole pixels, as the compositor samples
// the camera image at p - shift); pixels shifted in from outside are 0.
void shiftMask(const cv::Mat& hand, const Eigen::Vector2d& shiftPx, cv::Mat& out);
// The same into `out` kept at the hand's size and 0 where the moved hand is not: only
// the hand's bounding box `handBox` is read and its moved place written. Returns that
// place (clipped; empty when the hand moved out of the image or has no pixel).
cv::Rect shiftMaskWithin(const cv::Mat& hand, const cv::Rect& handBox, const cv::Point& shift, cv::Mat& out);

// The whole-pixel shift the compositor and shiftMask() use.
inline cv::Point wholePixels(const Eigen::Vector2d& shiftPx) {
  return {static_cast<int>(std::lround(shiftPx.x())), static_cast<int>(std::lround(shiftPx.y()))};
}

}  // namespace imp::vhmr
