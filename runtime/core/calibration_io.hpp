#pragma once
// Camera calibration files in OpenCV FileStorage YAML. A stereo file holds
// image_width, image_height, camera_matrix_left/right, distortion_coefficients_left/right,
// R and T (x_right = R x_left + T, metres) and, where known, avg_reprojection_error.
#include <string>

#include "hal/stereo_camera.hpp"

namespace imp::calibration {

Result<StereoCalibration> readStereo(const std::string& path);
// A stereo file, or a single-camera file (camera_matrix, distortion_coefficients,
// image_width, image_height): then both eyes are that camera and *isStereo is false.
Result<StereoCalibration> readStereoOrMono(const std::string& path, bool* isStereo);
Status writeStereo(const std::string& path, const StereoCalibration& calib,
                   double avgReprojectionErrorPx = -1);

}  // namespace imp::calibration
