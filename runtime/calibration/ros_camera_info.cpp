#include "runtime/calibration/ros_camera_info.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "runtime/core/file_write.hpp"

namespace imp::calibration {
namespace {

using Projection = Eigen::Matrix<double, 3, 4>;

template <class M>
void writeMatrix(std::ostream& out, const char* key, const M& m) {
  out << key << ":\n  rows: " << m.rows() << "\n  cols: " << m.cols() << "\n  data: [";
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) out << (r || c ? ", " : "") << m(r, c);
  out << "]\n";
}

Status writeFile(const std::string& path, const std::string& name, const CameraIntrinsics& camera,
                 const Eigen::Matrix3d& rectification, const Projection& projection) {
  std::ostringstream out;
  out << std::setprecision(12) << "image_width: " << camera.width << "\nimage_height: " << camera.height
      << "\ncamera_name: " << name << "\n";
  writeMatrix(out, "camera_matrix", camera.K);
  out << "distortion_model: plumb_bob\n";
  writeMatrix(out, "distortion_coefficients", Eigen::Matrix<double, 1, 5>(camera.distortion.transpose()));
  writeMatrix(out, "rectification_matrix", rectification);
  writeMatrix(out, "projection_matrix", projection);
  return files::writeAtomically(path, out.str());
}

cv::Mat toCv(const auto& m) {
  cv::Mat out;
  cv::eigen2cv(Eigen::MatrixXd(m), out);
  return out;
}

}  // namespace

Status writeRosCameraInfo(const std::string& path, const std::string& cameraName, const CameraIntrinsics& camera) {
  Projection P = Projection::Zero();
  P.leftCols<3>() = camera.K;
  return writeFile(path, cameraName, camera, Eigen::Matrix3d::Identity(), P);
}

Status writeRosStereoCameraInfo(const std::string& dir, const StereoCalibration& calib) {
  if (calib.left.width != calib.right.width || calib.left.height != calib.right.height)
    return fail(ErrorCode::InvalidArgument, "ROS stereo camera_info: both cameras need the same image size");
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(toCv(calib.left.K), toCv(calib.left.distortion), toCv(calib.right.K), toCv(calib.right.distortion),
                    cv::Size(calib.left.width, calib.left.height), toCv(calib.R), toCv(calib.T), R1, R2, P1, P2, Q,
                    cv::CALIB_ZERO_DISPARITY, 0);
  Eigen::Matrix3d rectLeft, rectRight;
  Projection projLeft, projRight;
  cv::cv2eigen(R1, rectLeft);
  cv::cv2eigen(R2, rectRight);
  cv::cv2eigen(P1, projLeft);
  cv::cv2eigen(P2, projRight);
  if (auto s = writeFile(dir + "/left.yaml", "left", calib.left, rectLeft, projLeft); !s) return s;
  return writeFile(dir + "/right.yaml", "right", calib.right, rectRight, projRight);
}

Result<std::vector<std::string>> exportRosCameraInfo(const std::string& dir, const StereoCalibration& calib, bool stereo) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return fail(ErrorCode::Io, dir + ": " + ec.message());
  if (!stereo) {
    if (auto s = writeRosCameraInfo(dir + "/camera.yaml", "camera", calib.left); !s) return std::unexpected(s.error());
    return std::vector<std::string>{dir + "/camera.yaml"};
  }
  if (auto s = writeRosStereoCameraInfo(dir, calib); !s) return std::unexpected(s.error());
  return std::vector<std::string>{dir + "/left.yaml", dir + "/right.yaml"};
}

}  // namespace imp::calibration
