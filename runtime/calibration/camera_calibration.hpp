#pragma once
// Intrinsic and stereo calibration from images of a chessboard or of a planar
// AprilTag board (OpenCV calibrateCamera / stereoCalibrate). Every image that
// cannot be used is listed with its reason; progress is reported per image.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hal/stereo_camera.hpp"
#include "runtime/core/product/board.hpp"

namespace imp::calibration {

struct CalibrationTarget {
  // Chessboard: inner corners per row (cols) and column (rows), square edge in metres.
  int cols = 0, rows = 0;
  double square = 0;
  // Or a planar tag board (all tags in its z = 0 plane).
  std::optional<product::Board> board;
};

struct RejectedImage {
  std::string path;
  std::string reason;
};

using Progress = std::function<void(int done, int total, const std::string& path)>;

struct MonoResult {
  CameraIntrinsics intrinsics;
  double rmsPx = 0;
  int usedImages = 0;
  std::vector<RejectedImage> rejected;
};

struct StereoResult {
  StereoCalibration calibration;
  double rmsPx = 0;  // stereoCalibrate's RMS over both eyes
  double leftRmsPx = 0, rightRmsPx = 0;
  int usedPairs = 0;
  std::vector<RejectedImage> rejected;
};

Status checkTarget(const CalibrationTarget& target);
Result<MonoResult> calibrateCamera(const std::vector<std::string>& images, const CalibrationTarget& target,
                                   const Progress& progress = {});
Result<StereoResult> calibrateStereo(const std::vector<std::string>& left, const std::vector<std::string>& right,
                                     const CalibrationTarget& target, const Progress& progress = {});

// Single-camera file: camera_matrix, distortion_coefficients, image_width, image_height, avg_reprojection_error.
Status writeMono(const std::string& path, const CameraIntrinsics& intrinsics, double avgReprojectionErrorPx);

}  // namespace imp::calibration
