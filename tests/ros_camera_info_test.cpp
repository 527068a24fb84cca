#include <gtest/gtest.h>

#include <filesystem>

#include "runtime/core/calibration_io.hpp"
#include "runtime/calibration/ros_camera_info.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "run_imp.hpp"
#include "test_config.hpp"

namespace imp {
namespace {

struct TempDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("imp_ros_" + std::to_string(::getpid()) + "_" + std::to_string(rand()));
  ~TempDir() { std::filesystem::remove_all(path); }
};

// A matrix of the ROS file: {rows, cols, data}.
Eigen::MatrixXd matrix(const ParamNode& file, const std::string& key, int rows, int cols) {
  const ParamNode& m = *file.at(key).value();
  EXPECT_EQ(*m.get<int>("rows"), rows) << key;
  EXPECT_EQ(*m.get<int>("cols"), cols) << key;
  auto data = m.at("data").value()->asNumbers(static_cast<std::size_t>(rows * cols));
  EXPECT_TRUE(data) << key;
  Eigen::MatrixXd out(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) out(r, c) = (*data)[static_cast<std::size_t>(r * cols + c)];
  return out;
}

Eigen::Vector2d project(const Eigen::MatrixXd& P, const Eigen::Vector3d& X) {
  const Eigen::Vector3d q = P * X.homogeneous();
  return q.head<2>() / q.z();
}

// The stereo export is what ROS' stereo_image_proc needs: each file carries its camera's
// K and distortion, and after rectification a point lands on the same row in both
// images with the disparity fx' * baseline / Z.
TEST(RosCameraInfo, StereoFilesRectifyToRowsAndTheBaseline) {
  auto calib = calibration::readStereo(test::configPath("calibration/sim-stereo.yaml"));
  ASSERT_TRUE(calib);
  TempDir dir;
  auto files = calibration::exportRosCameraInfo(dir.path.string(), *calib, true);
  ASSERT_TRUE(files) << files.error().message;
  ASSERT_EQ(files->size(), 2u);
  auto left = config::loadYaml((dir.path / "left.yaml").string());
  auto right = config::loadYaml((dir.path / "right.yaml").string());
  ASSERT_TRUE(left && right);
  EXPECT_EQ(*left->get<int>("image_width"), calib->left.width);
  EXPECT_EQ(*right->get<int>("image_height"), calib->right.height);
  EXPECT_EQ(*left->get<std::string>("distortion_model"), "plumb_bob");
  EXPECT_EQ(*right->get<std::string>("camera_name"), "right");
  EXPECT_LT((matrix(*left, "camera_matrix", 3, 3) - calib->left.K).norm(), 1e-9);
  EXPECT_LT((matrix(*right, "distortion_coefficients", 1, 5).transpose() - calib->right.distortion).norm(), 1e-12);
  const Eigen::Matrix3d R1 = matrix(*left, "rectification_matrix", 3, 3), R2 = matrix(*right, "rectification_matrix", 3, 3);
  const Eigen::MatrixXd P1 = matrix(*left, "projection_matrix", 3, 4), P2 = matrix(*right, "projection_matrix", 3, 4);
  EXPECT_NEAR(-P2(0, 3) / P2(0, 0), calib->T.norm(), 1e-9) << "Tx = -fx' * baseline";
  EXPECT_NEAR(P1(0, 3), 0.0, 1e-12);
  for (const Eigen::Vector3d& X_left : {Eigen::Vector3d(0.1, -0.05, 0.6), Eigen::Vector3d(-0.2, 0.1, 1.5)}) {
    // P1 and P2 both take points in the rectified left frame (R1 x_left); the right
    // image is also the right camera's own view rotated by R2.
    const Eigen::Vector3d rectified = R1 * X_left;
    const Eigen::Vector2d l = project(P1, rectified), r = project(P2, rectified);
    const Eigen::Vector3d q = P2.leftCols(3) * (R2 * (calib->R * X_left + calib->T));
    EXPECT_LT((r - q.head<2>() / q.z()).norm(), 1e-6);
    EXPECT_NEAR(l.y(), r.y(), 1e-6);
    EXPECT_NEAR(l.x() - r.x(), P1(0, 0) * calib->T.norm() / rectified.z(), 1e-6);
  }
}

// One camera: identity rectification and P = [K | 0]; bad input exits 2 naming the file.
TEST(RosCameraInfo, CliExportsOneCameraAndRejectsAMissingFile) {
  TempDir dir;
  auto calib = calibration::readStereo(test::configPath("calibration/sim-stereo.yaml"));
  ASSERT_TRUE(calib);
  auto files = calibration::exportRosCameraInfo(dir.path.string(), *calib, false);
  ASSERT_TRUE(files);
  auto file = config::loadYaml((dir.path / "camera.yaml").string());
  ASSERT_TRUE(file);
  EXPECT_LT((matrix(*file, "rectification_matrix", 3, 3) - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(3, 4);
  P.leftCols(3) = calib->left.K;
  EXPECT_LT((matrix(*file, "projection_matrix", 3, 4) - P).norm(), 1e-9);

  auto ok = test::runImp("calibrate export-ros --calib " + test::configPath("calibration/sim-stereo.yaml") + " --out " +
                         (dir.path / "cli").string());
  EXPECT_EQ(ok.exitCode, 0) << ok.output;
  EXPECT_TRUE(std::filesystem::exists(dir.path / "cli" / "right.yaml"));
  auto missing = test::runImp("calibrate export-ros --calib " + (dir.path / "absent.yaml").string() + " --out " +
                              (dir.path / "x").string());
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_NE(missing.output.find("absent.yaml"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace imp
