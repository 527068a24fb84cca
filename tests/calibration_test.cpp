#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "runtime/core/calibration_io.hpp"
#include "runtime/calibration/camera_calibration.hpp"
#include "runtime/core/image_mat.hpp"
#include "sim_devices/register_cameras.hpp"
#include "test_config.hpp"

namespace imp {
namespace {

// Renders the calibration session's 12 viewpoints (one frame per second) to PNG.
struct Session {
  std::filesystem::path dir;
  std::vector<std::string> left, right;
  StereoCalibration truth;
  ~Session() { std::filesystem::remove_all(dir); }
};

void render(const std::string& configName, Session& s) {
  auto loaded = config::loadYaml(test::configPath("sim/" + configName));
  ASSERT_TRUE(loaded) << loaded.error().message;
  const ParamNode config = test::withSection(
      *loaded, "rig", "devices:\n  camera:\n    backend: sim\n    fps: 1\n    noise_sigma: 1.0\n    blur_sigma: 0.5\n    calibration: " +
                          test::configPath("calibration/sim-stereo.yaml") + "\n");
  DeviceRegistry registry;
  sim::registerSimCameras(registry);
  RigContext context;
  auto cam = registry.create<StereoCamera>({"camera", *config.atPath({"rig", "devices", "camera"}).value(), test::withRunConfig(context, config)});
  ASSERT_TRUE(cam) << cam.error().message;
  ASSERT_TRUE((*cam)->start());
  s.truth = (*cam)->calibration();
  s.dir = std::filesystem::temp_directory_path() / ("imp_calib_" + std::to_string(::getpid()) + configName);
  std::filesystem::create_directories(s.dir);
  for (int i = 0; i < 12; ++i) {
    auto lease = (*cam)->acquire(1'000'000'000);
    ASSERT_TRUE(lease);
    for (int e = 0; e < 2; ++e) {
      const std::string path = (s.dir / ((e ? "right_" : "left_") + std::to_string(i) + ".png")).string();
      ASSERT_TRUE(cv::imwrite(path, toMat(e ? (*lease)->right : (*lease)->left)));
      (e ? s.right : s.left).push_back(path);
    }
  }
}

void expectIntrinsicsNear(const CameraIntrinsics& got, const CameraIntrinsics& truth) {
  for (auto [r, c] : {std::pair{0, 0}, {1, 1}, {0, 2}, {1, 2}})
    EXPECT_NEAR(got.K(r, c), truth.K(r, c), 0.005 * truth.K(r, c)) << "K(" << r << "," << c << ")";
}

void expectStereoNear(const calibration::StereoResult& r, const StereoCalibration& truth) {
  expectIntrinsicsNear(r.calibration.left, truth.left);
  expectIntrinsicsNear(r.calibration.right, truth.right);
  EXPECT_NEAR(r.calibration.T.norm(), truth.T.norm(), 1e-3);  // baseline within 1 mm
  EXPECT_LT(Eigen::AngleAxisd(r.calibration.R.transpose() * truth.R).angle(), 0.2 * M_PI / 180);
  EXPECT_LT(r.rmsPx, 0.5);
}

TEST(Calibration, ChessboardRecoversIntrinsicsAndBaseline) {
  Session s;
  render("calibration-chessboard.yaml", s);
  calibration::CalibrationTarget target{9, 6, 0.025, std::nullopt};
  auto mono = calibration::calibrateCamera(s.left, target);
  ASSERT_TRUE(mono) << mono.error().message;
  EXPECT_EQ(mono->usedImages, 12);
  expectIntrinsicsNear(mono->intrinsics, s.truth.left);
  auto stereo = calibration::calibrateStereo(s.left, s.right, target);
  ASSERT_TRUE(stereo) << stereo.error().message;
  expectStereoNear(*stereo, s.truth);
  std::printf("chessboard: mono rms %.3f px, stereo rms %.3f px, baseline %.5f m (truth %.5f)\n", mono->rmsPx,
              stereo->rmsPx, stereo->calibration.T.norm(), s.truth.T.norm());
}

TEST(Calibration, TagBoardRecoversIntrinsicsAndBaseline) {
  Session s;
  render("calibration-tags.yaml", s);
  auto boardYaml = config::loadYaml(test::configPath("boards/calibration-grid.yaml"));
  ASSERT_TRUE(boardYaml);
  calibration::CalibrationTarget target;
  target.board = *product::Board::parse(*boardYaml);
  auto stereo = calibration::calibrateStereo(s.left, s.right, target);
  ASSERT_TRUE(stereo) << stereo.error().message;
  expectStereoNear(*stereo, s.truth);
  std::printf("tag board: stereo rms %.3f px, baseline %.5f m (truth %.5f)\n", stereo->rmsPx,
              stereo->calibration.T.norm(), s.truth.T.norm());
}

TEST(Calibration, UnusableImagesAreListedWithTheirReason) {
  Session s;
  render("calibration-chessboard.yaml", s);
  const std::string blank = (s.dir / "blank.png").string(), junk = (s.dir / "junk.png").string();
  cv::imwrite(blank, cv::Mat(600, 800, CV_8UC3, cv::Scalar::all(90)));
  std::ofstream(junk) << "not a png";
  std::vector<std::string> images = s.left;
  images.push_back(blank);
  images.push_back(junk);
  int calls = 0;
  auto mono = calibration::calibrateCamera(images, {9, 6, 0.025, std::nullopt},
                                           [&](int done, int total, const std::string&) { calls += done <= total; });
  ASSERT_TRUE(mono);
  EXPECT_EQ(calls, 14);
  ASSERT_EQ(mono->rejected.size(), 2u);
  EXPECT_EQ(mono->rejected[0].path, blank);
  EXPECT_NE(mono->rejected[0].reason.find("chessboard 9x6 not found"), std::string::npos);
  EXPECT_NE(mono->rejected[1].reason.find("not an image"), std::string::npos);
  auto tooFew = calibration::calibrateCamera({blank, junk}, {9, 6, 0.025, std::nullopt});
  ASSERT_FALSE(tooFew);
  EXPECT_NE(tooFew.error().message.find("usable images"), std::string::npos);
}

}  // namespace
}  // namespace imp
