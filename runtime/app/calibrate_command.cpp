// `imp calibrate camera|stereo`: intrinsics (and left->right extrinsics) from images
// of a chessboard or a planar AprilTag board, written as OpenCV FileStorage YAML and,
// with --ros-camera-info, as ROS camera_info YAML; `imp calibrate export-ros` converts
// an existing calibration file.
#include <cstdio>
#include <iostream>

#include "runtime/app/calibrate_color.hpp"
#include "runtime/app/calibrate_haptic.hpp"
#include "runtime/app/command.hpp"
#include "runtime/core/calibration_io.hpp"
#include "runtime/calibration/camera_calibration.hpp"
#include "runtime/calibration/ros_camera_info.hpp"

namespace imp::app {
namespace {

struct CalibrateArgs {
  std::string chessboard;  // "9x6"
  double square = 0;
  std::string board;
  std::string out;
  std::string rosDir;  // also write ROS camera_info YAML here
  std::vector<std::string> images, left, right;
};

struct ExportRosArgs {
  std::string calib, out;
};

Result<calibration::CalibrationTarget> target(const CalibrateArgs& a) {
  calibration::CalibrationTarget t;
  if (!a.board.empty() == !a.chessboard.empty())
    return fail(ErrorCode::InvalidArgument, "give either --chessboard COLSxROWS --square M or --board FILE");
  if (!a.board.empty()) {
    auto yaml = loadConfig(a.board);
    if (!yaml) return std::unexpected(yaml.error());
    auto board = product::Board::parse(*yaml);
    if (!board) return std::unexpected(board.error());
    t.board = std::move(*board);
  } else if (std::sscanf(a.chessboard.c_str(), "%dx%d", &t.cols, &t.rows) != 2) {
    return fail(ErrorCode::InvalidArgument, "--chessboard '" + a.chessboard + "': expected COLSxROWS inner corners, e.g. 9x6");
  }
  t.square = a.square;
  if (auto s = calibration::checkTarget(t); !s) return std::unexpected(s.error());
  return t;
}

void progress(int done, int total, const std::string& path) {
  std::fprintf(stderr, "calibrate: [%d/%d] %s\n", done, total, path.c_str());
}

void listRejected(const std::vector<calibration::RejectedImage>& rejected) {
  for (const auto& r : rejected) std::cout << "  not used: " << r.path << ": " << r.reason << "\n";
}

int exportRos(const std::string& dir, const StereoCalibration& calib, bool stereo) {
  auto files = calibration::exportRosCameraInfo(dir, calib, stereo);
  if (!files) return reportError(files.error(), kExitFailure);
  for (const std::string& f : *files) std::printf("ROS camera_info -> %s\n", f.c_str());
  return kExitOk;
}

int calibrateCamera(const CalibrateArgs& a) {
  auto t = target(a);
  if (!t) return reportError(t.error(), kExitUsage);
  auto r = calibration::calibrateCamera(a.images, *t, progress);
  if (!r) return reportError(r.error(), exitCodeFor(r.error()));
  if (auto s = calibration::writeMono(a.out, r->intrinsics, r->rmsPx); !s) return reportError(s.error(), kExitFailure);
  const auto& K = r->intrinsics.K;
  std::printf("calibrated from %d of %zu images: fx %.2f fy %.2f cx %.2f cy %.2f, reprojection RMS %.3f px -> %s\n",
              r->usedImages, a.images.size(), K(0, 0), K(1, 1), K(0, 2), K(1, 2), r->rmsPx, a.out.c_str());
  listRejected(r->rejected);
  if (!a.rosDir.empty()) return exportRos(a.rosDir, {r->intrinsics, r->intrinsics}, false);
  return kExitOk;
}

int calibrateStereo(const CalibrateArgs& a) {
  auto t = target(a);
  if (!t) return reportError(t.error(), kExitUsage);
  auto r = calibration::calibrateStereo(a.left, a.right, *t, progress);
  if (!r) return reportError(r.error(), exitCodeFor(r.error()));
  if (auto s = calibration::writeStereo(a.out, r->calibration, r->rmsPx); !s) return reportError(s.error(), kExitFailure);
  std::printf("calibrated from %d of %zu pairs: baseline %.2f mm, reprojection RMS %.3f px (left %.3f, right %.3f) -> %s\n",
              r->usedPairs, a.left.size(), r->calibration.T.norm() * 1e3, r->rmsPx, r->leftRmsPx, r->rightRmsPx,
              a.out.c_str());
  listRejected(r->rejected);
  if (!a.rosDir.empty()) return exportRos(a.rosDir, r->calibration, true);
  return kExitOk;
}

int exportRosFile(const ExportRosArgs& a) {
  bool stereo = false;
  auto calib = calibration::readStereoOrMono(a.calib, &stereo);
  if (!calib) return reportError(calib.error(), kExitUsage);
  return exportRos(a.out, *calib, stereo);
}

void targetOptions(CLI::App* cmd, CalibrateArgs& a) {
  cmd->add_option("--chessboard", a.chessboard, "Chessboard inner corners, COLSxROWS (e.g. 9x6)");
  cmd->add_option("--square", a.square, "Chessboard square edge in metres")->check(finiteWithin(0.001, 1));
  cmd->add_option("--board", a.board, "Planar AprilTag board YAML instead of a chessboard");
  cmd->add_option("--out", a.out, "Calibration file to write (OpenCV FileStorage YAML)")->required();
  cmd->add_option("--ros-camera-info", a.rosDir, "Also write ROS camera_info YAML into this directory");
}

CLI::App* cameraOptions(CLI::App& calibrate, CalibrateArgs& a) {
  CLI::App* camera = calibrate.add_subcommand("camera", "Intrinsics and distortion of one camera");
  targetOptions(camera, a);
  camera->add_option("IMAGES", a.images, "Images of the target")->required();
  return camera;
}

CLI::App* stereoOptions(CLI::App& calibrate, CalibrateArgs& a) {
  CLI::App* stereo = calibrate.add_subcommand("stereo", "Both cameras and the left->right extrinsics (R, T)");
  targetOptions(stereo, a);
  stereo->add_option("--left", a.left, "Left images")->required();
  stereo->add_option("--right", a.right, "Right images, in the same order")->required();
  return stereo;
}

CLI::App* exportRosOptions(CLI::App& calibrate, ExportRosArgs& a) {
  CLI::App* ros = calibrate.add_subcommand("export-ros", "A calibration file as ROS camera_info YAML");
  ros->add_option("--calib", a.calib, "Stereo or one-camera calibration (OpenCV FileStorage YAML)")->required();
  ros->add_option("--out", a.out, "Directory for left.yaml/right.yaml (stereo) or camera.yaml")->required();
  return ros;
}

}  // namespace

Command addCalibrateCommand(CLI::App& app) {
  CLI::App* calibrate = app.add_subcommand("calibrate", "Camera calibration from images, colour keys, the haptic device's place");
  return commandGroup(calibrate, {addCommand<CalibrateArgs>(*calibrate, cameraOptions, calibrateCamera),
                                  addCommand<CalibrateArgs>(*calibrate, stereoOptions, calibrateStereo),
                                  addCommand<ExportRosArgs>(*calibrate, exportRosOptions, exportRosFile),
                                  addCommand<CalibrateColorArgs>(*calibrate, addCalibrateColor, calibrateColor),
                                  addCommand<CalibrateHapticArgs>(*calibrate, addCalibrateHaptic, calibrateHaptic)});
}

}  // namespace imp::app
