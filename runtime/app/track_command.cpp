// `imp track --calib FILE --board FILE LEFT [RIGHT]`: the pose of a board in one
// stereo pair (or one image) as a JSON object, for scripts and for checking a rig.
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "runtime/app/command.hpp"
#include "runtime/core/calibration_io.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/tracking/stereo_tracker.hpp"

namespace imp::app {
namespace {

struct TrackArgs {
  std::string calib, board, left, right;
  float decimate = 1.0f;
};

// The pose as one JSON line: the mode, R (row-major) and t of T_camL_board (null when
// lost), the tags used per image and the timings.
json::Json poseJson(const tracking::TrackingResult& r, TimestampNs t0, TimestampNs t1, TimestampNs t2) {
  json::Json j = {{"mode", tracking::toString(r.mode)}, {"R", nullptr}, {"t", nullptr}};
  if (!r.lost) {
    const Eigen::Matrix3d& R = r.T_camL_board.linear();
    const Eigen::Vector3d& t = r.T_camL_board.translation();
    j["R"] = json::Json::array();
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) j["R"].push_back(json::fixed(R(row, col), 9));
    j["t"] = {json::fixed(t.x(), 6), json::fixed(t.y(), 6), json::fixed(t.z(), 6)};
  }
  j["tags"] = {{"left", r.tagsLeft}, {"right", r.tagsRight}};
  j["rms_px"] = json::fixed(r.rmsPx, 4);
  j["time_us"] = json::fixed((t2 - t0) / 1e3, 1);
  j["detect_us"] = json::fixed((t1 - t0) / 1e3, 1);
  j["pose_us"] = json::fixed((t2 - t1) / 1e3, 1);
  return j;
}

Result<cv::Mat> readGray(const std::string& path, const CameraIntrinsics& intr) {
  if (!std::filesystem::exists(path)) return fail(ErrorCode::NotFound, path + ": no such image");
  cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (img.empty()) return fail(ErrorCode::InvalidArgument, path + ": not an image OpenCV can read");
  if (img.cols != intr.width || img.rows != intr.height)
    return fail(ErrorCode::InvalidArgument, path + ": image is " + std::to_string(img.cols) + "x" +
                                                std::to_string(img.rows) + " but the calibration is for " +
                                                std::to_string(intr.width) + "x" + std::to_string(intr.height));
  return img;
}

int track(const TrackArgs& args) {
  bool stereoCalib = false;
  auto calib = calibration::readStereoOrMono(args.calib, &stereoCalib);
  if (!calib) return reportError(calib.error(), kExitUsage);
  if (!args.right.empty() && !stereoCalib)
    return reportError({ErrorCode::InvalidArgument, args.calib + ": a right image needs a stereo calibration"}, kExitUsage);
  auto boardYaml = loadConfig(args.board);
  if (!boardYaml) return reportError(boardYaml.error(), kExitUsage);
  auto board = product::Board::parse(*boardYaml);
  if (!board) return reportError(board.error(), kExitUsage);
  auto detector = tracking::AprilTagDetector::create({.family = board->family(), .decimate = args.decimate});
  if (!detector) return reportError(detector.error(), kExitUsage);

  std::vector<tracking::TagDetection> found[2];
  const std::string* paths[2] = {&args.left, &args.right};
  const TimestampNs t0 = monotonicNowNs();
  for (int eye = 0; eye < 2; ++eye) {
    if (paths[eye]->empty()) continue;
    auto gray = readGray(*paths[eye], eye == 0 ? calib->left : calib->right);
    if (!gray) return reportError(gray.error(), kExitUsage);
    auto d = (*detector)->detect(toView(*gray, PixelFormat::Gray8));
    if (!d) return reportError(d.error(), kExitFailure);
    found[eye] = **d;
  }
  const TimestampNs t1 = monotonicNowNs();
  tracking::StereoTracker tracker(*board, *calib);
  const tracking::TrackingResult& r = tracker.track(found[0], found[1]);
  const TimestampNs t2 = monotonicNowNs();

  std::printf("%s\n", json::formatJson(poseJson(r, t0, t1, t2)).c_str());
  return kExitOk;
}

}  // namespace

Command addTrackCommand(CLI::App& app) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand("track", "Board pose (T_camL_board) in one image or a stereo pair, as JSON");
  cmd->add_option("--calib", args->calib, "Calibration (OpenCV FileStorage YAML, stereo or mono)")->required();
  cmd->add_option("--board", args->board, "Board YAML (family, tags with id, size, position, rpy_deg)")->required();
  cmd->add_option("--decimate", args->decimate, "AprilTag quad decimation")->capture_default_str();
  cmd->add_option("LEFT", args->left, "Left image")->required();
  cmd->add_option("RIGHT", args->right, "Right image (optional)");
  return {cmd, [args] { return track(*args); }};
}

}  // namespace imp::app
