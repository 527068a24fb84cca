// `imp calibrate color --live`: the interactive application of dissertation 3.3.1 -
// the camera image with the key region tinted, trackbars for kh, ks, ki and t, and
// keys to sample the glove rectangle, save and quit. The tuning itself lives in
// runtime/calibration/color_calibration_live (tested without a window); this file is
// the window around it.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <opencv2/imgproc.hpp>

#include "runtime/app/calibrate_color.hpp"
#include "runtime/app/command.hpp"
#include "runtime/app/display_check.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/calibration/color_calibration_live.hpp"
#include "runtime/calibration/color_images.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/core/file_write.hpp"
#include "runtime/pipeline/frame_source.hpp"

#ifdef IMP_HAVE_HIGHGUI
#include <opencv2/highgui.hpp>
#endif

namespace imp::app {
namespace {

constexpr const char* kWindow = "imp calibrate color";
constexpr int kFramesPerScriptedKey = 5;  // let the preview show a few frames between keys
constexpr int kDefaultRectPx = 60;

std::string headlessHint() {
  return "calibrate headless from images instead: imp calibrate color --image FILE... --rect X Y W H "
         "[--write vision.yaml] (frames to mark can come from `imp run --record DIR`)";
}

// Where `s` saves: --write, or the file the run config's `vision` section comes from
// when it is a file of its own (an !include) on disk.
Result<std::string> saveTarget(const CalibrateColorArgs& args, const ParamNode& config) {
  if (!args.write.empty()) return args.write;
  const ParamNode* vision = config.find("vision");
  if (vision != nullptr && vision->file() != config.file() && vision->file().rfind(config::kEmbeddedPrefix, 0) != 0 &&
      std::filesystem::exists(vision->file()))
    return vision->file();
  return fail(ErrorCode::InvalidArgument,
              "pass --write FILE: the config's vision section is not a file of its own on disk to save into");
}

vision::KeyColorParams startParams(const ParamNode& config) {
  const ParamNode* seg = config.find("vision") ? config.find("vision")->find("segmentation") : nullptr;
  if (seg == nullptr) return {};
  return vision::KeyColorParams::parse(*seg).value_or(vision::KeyColorParams{});
}

calibration::PixelRect startRect(const CalibrateColorArgs& args, const CameraMode& mode) {
  if (args.rect.size() == 4) return {args.rect[0], args.rect[1], args.rect[2], args.rect[3]};
  return {(mode.width - kDefaultRectPx) / 2, (mode.height - kDefaultRectPx) / 2, kDefaultRectPx, kDefaultRectPx};
}

// The camera image with the key region tinted magenta, the rectangle and the status.
cv::Mat preview(const cv::Mat& bgr, const cv::Mat& mask, const calibration::LiveColorCalibration& session) {
  cv::Mat shown = bgr.clone();
  shown.setTo(cv::Scalar(255, 0, 255), mask);
  cv::addWeighted(bgr, 0.5, shown, 0.5, 0, shown);
  const calibration::PixelRect& r = session.rect();
  cv::rectangle(shown, cv::Rect(r.x, r.y, r.width, r.height), cv::Scalar(0, 255, 255), 1);
  const std::string line = session.statusLine();
  cv::putText(shown, line, {8, shown.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3);
  cv::putText(shown, line, {8, shown.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1);
  return shown;
}

int save(const calibration::LiveColorCalibration& session, const std::string& path) {
  const std::string yaml = calibration::visionYaml(session.evaluation(), path, std::to_string(session.samples()) + " live sample(s)");
  if (auto s = files::writeAtomically(path, yaml); !s) return reportError(s.error(), kExitFailure);
  std::printf("%s# written to %s\n", yaml.c_str(), path.c_str());
  return kExitOk;
}

#ifdef IMP_HAVE_HIGHGUI

void showTrackbars(const calibration::TrackbarPositions& b) {
  cv::setTrackbarPos("kh", kWindow, b.kh);
  cv::setTrackbarPos("ks", kWindow, b.ks);
  cv::setTrackbarPos("ki", kWindow, b.ki);
  cv::setTrackbarPos("t", kWindow, b.t);
}

calibration::TrackbarPositions readTrackbars() {
  return {cv::getTrackbarPos("kh", kWindow), cv::getTrackbarPos("ks", kWindow), cv::getTrackbarPos("ki", kWindow),
          cv::getTrackbarPos("t", kWindow)};
}

void openWindow(const calibration::LiveColorCalibration& session) {
  cv::namedWindow(kWindow, cv::WINDOW_AUTOSIZE);
  for (const char* bar : {"kh", "ks", "ki", "t"}) cv::createTrackbar(bar, kWindow, nullptr, calibration::kTrackbarSteps);
  showTrackbars(calibration::toTrackbars(session.params()));
}

// The camera image with the key region (the formula itself, not a table: a trackbar
// move shows at once, without a rebuild) tinted, in the window.
Status showFrame(const ImageView& img, const calibration::LiveColorCalibration& session,
                 std::vector<std::uint8_t>& maskPixels) {
  cv::Mat bgr(img.height, img.width, CV_8UC3, img.data, img.stride);
  if (img.format == PixelFormat::Rgb8) {
    cv::Mat converted;
    cv::cvtColor(bgr, converted, cv::COLOR_RGB2BGR);
    bgr = converted;
  }
  maskPixels.resize(static_cast<std::size_t>(img.width) * img.height);
  cv::Mat mask(img.height, img.width, CV_8U, maskPixels.data());
  const ImageView maskView{img.width, img.height, static_cast<std::size_t>(img.width), PixelFormat::Gray8,
                           maskPixels.data()};
  if (auto s = vision::segmentWithFormula(img, maskView, session.params()); !s) return s;
  cv::imshow(kWindow, preview(bgr, mask, session));
  return {};
}

// This frame's key: typed, or with --keys one scripted key every few frames ('q' after the last).
int keyOf(const CalibrateColorArgs& args, int frame, std::size_t& nextKey) {
  const int typed = cv::waitKey(1);
  if (args.keys.empty()) return typed;
  if (frame > 0 && frame % kFramesPerScriptedKey == 0) return nextKey < args.keys.size() ? args.keys[nextKey++] : 'q';
  return -1;
}

// What the key did to the session: nullopt to go on, else the exit code (quit, a failed save).
std::optional<int> act(calibration::LiveColorCalibration& session, int key, const ImageView& img,
                       const std::string& target, bool& saved) {
  switch (session.onKey(key & 0xFF, img)) {
    case calibration::LiveColorCalibration::Action::Sampled:
      showTrackbars(calibration::toTrackbars(session.params()));
      std::fprintf(stderr, "imp calibrate color: %s\n", session.statusLine().c_str());
      break;
    case calibration::LiveColorCalibration::Action::SampleFailed:
      std::fprintf(stderr, "imp calibrate color: %s\n", session.statusLine().c_str());
      break;
    case calibration::LiveColorCalibration::Action::Save:
      if (int rc = save(session, target); rc != kExitOk) return rc;
      saved = true;
      break;
    case calibration::LiveColorCalibration::Action::Quit:
      cv::destroyWindow(kWindow);
      if (!saved) std::fprintf(stderr, "imp calibrate color: quit without saving (press s to save)\n");
      return kExitOk;
    case calibration::LiveColorCalibration::Action::None: break;
  }
  return std::nullopt;
}

// Frames until q/Esc, the window is closed, or the camera fails (the frame source's hook).
int previewLoop(StereoCamera& camera, calibration::LiveColorCalibration& session, const CalibrateColorArgs& args,
                const std::string& target) {
  openWindow(session);
  pipeline::FrameSourceOptions options;
  options.timeoutNs = 2'000'000'000;
  options.endAtRecordingEnd = false;  // a replay's end is a camera failure here too
  std::vector<std::uint8_t> maskPixels;
  std::size_t nextKey = 0;
  bool saved = false;
  std::optional<int> rc;
  auto shown = pipeline::pullFrames(camera, options, [&](std::uint64_t frame, const StereoFrame& f) -> Result<pipeline::FrameAction> {
    const ImageView& img = f.left;
    if (auto s = showFrame(img, session, maskPixels); !s) return std::unexpected(s.error());
    const int key = keyOf(args, static_cast<int>(frame), nextKey);
    if (key < 0 && cv::getWindowProperty(kWindow, cv::WND_PROP_VISIBLE) < 1) return pipeline::FrameAction::Stop;  // closed
    session.onTrackbars(readTrackbars());
    rc = act(session, key, img, target, saved);
    return rc ? pipeline::FrameAction::Stop : pipeline::FrameAction::Next;
  });
  if (!shown) return std::cerr << "imp: " << shown.error().message << "\n", kExitFailure;
  if (rc) return *rc;
  cv::destroyWindow(kWindow);
  return kExitOk;
}

#endif

}  // namespace

int calibrateColorLive(const CalibrateColorArgs& args) {
#ifndef IMP_HAVE_HIGHGUI
  std::cerr << "imp calibrate color --live: this build has no OpenCV highgui (libopencv-highgui-dev); "
            << headlessHint() << "\n";
  return kExitFailure;
#else
  if (const std::string problem = displayProblem(); !problem.empty())
    return std::cerr << "imp calibrate color --live: " << problem << ": the preview window needs a display; "
                     << headlessHint() << "\n",
           kExitFailure;
  auto config = loadConfig(args.config.empty() ? config::kDefaultConfig : args.config);
  if (!config) return reportError(config.error(), exitCodeFor(config.error()));
  auto target = saveTarget(args, *config);
  if (!target) return std::cerr << "imp calibrate color --live: " << target.error().message << "\n", kExitUsage;
  auto rig = buildRig(*config, (std::filesystem::temp_directory_path() / "imp-calibrate").string());
  if (!rig) return reportError(rig.error(), exitCodeFor(rig.error()));
  if (auto s = rig->camera->start(); !s) return reportError(s.error(), kExitFailure);
  const calibration::PixelRect rect = startRect(args, rig->camera->mode());
  if (auto s = calibration::checkRect(rect, rig->camera->mode().width, rig->camera->mode().height); !s)
    return std::cerr << "imp calibrate color --live: --rect: " << s.error().message << "\n", kExitUsage;
  calibration::LiveColorCalibration session(startParams(*config), rect);
  std::fprintf(stderr, "imp calibrate color: saving to %s on s; hold the glove in the yellow rectangle, press space\n",
               target->c_str());
  const int rc = previewLoop(*rig->camera, session, args, *target);
  (void)rig->camera->stop();
  return rc;
#endif
}

}  // namespace imp::app
