#pragma once
// Calibration exported as ROS camera_info YAML (camera_calibration_parsers' format:
// image_width, image_height, camera_name, camera_matrix, distortion_model plumb_bob,
// distortion_coefficients, rectification_matrix, projection_matrix), so the HMD's
// cameras can be used by ROS nodes (image_proc, stereo_image_proc) as calibrated here.
#include <string>
#include <vector>

#include "hal/stereo_camera.hpp"

namespace imp::calibration {

// One camera: no rectification, P = [K | 0].
Status writeRosCameraInfo(const std::string& path, const std::string& cameraName, const CameraIntrinsics& camera);

// Both cameras, rectified as ROS' stereo calibrator does (OpenCV stereoRectify with
// zero disparity at infinity): `dir`/left.yaml and `dir`/right.yaml, the right
// projection carrying Tx = -fx' * baseline.
Status writeRosStereoCameraInfo(const std::string& dir, const StereoCalibration& calib);

// Into `dir` (created): left.yaml and right.yaml when `stereo`, else camera.yaml from
// the left camera. Returns the files written.
Result<std::vector<std::string>> exportRosCameraInfo(const std::string& dir, const StereoCalibration& calib, bool stereo);

}  // namespace imp::calibration
