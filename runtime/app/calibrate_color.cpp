#include "runtime/app/calibrate_color.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/app/command.hpp"
#include "runtime/calibration/color_calibration.hpp"
#include "runtime/calibration/color_calibration_live.hpp"
#include "runtime/core/image_write.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/vision/fingertip_finder.hpp"

namespace imp::app {
namespace {

int usage(const std::string& message) {
  std::cerr << "imp calibrate color: " << message << "\n";
  return kExitUsage;
}

ImageView viewOf(cv::Mat& m, PixelFormat f) { return ImageView{m.cols, m.rows, m.step, f, m.data}; }

// The fingertip section of an existing vision file survives a recalibration.
vision::FingertipParams existingFingertip(const std::string& path) {
  if (!std::filesystem::exists(path)) return {};
  auto node = config::loadYaml(path);
  if (!node) return {};
  const ParamNode* tip = node->find("fingertip");
  if (tip == nullptr) return {};
  return vision::FingertipParams::parse(*tip).value_or(vision::FingertipParams{});
}

}  // namespace

std::string visionYaml(const calibration::ColorCalibrationResult& r, const std::string& keepFingertipOf,
                       const std::string& source) {
  const vision::KeyColorParams& p = r.params;
  const vision::FingertipParams tip = existingFingertip(keepFingertipOf);
  char buf[1400];
  std::snprintf(buf, sizeof buf,
                "# Written by `imp calibrate color` from %s: %zu glove and %zu background pixels,\n"
                "# hit rate %.4f on the glove, false-positive rate %.6f on the background.\n"
                "segmentation:\n"
                "  key_hsi: [%.4f, %.4f, %.4f]  # hue (fraction of a turn), saturation, intensity\n"
                "  weights: [%.6f, %.6f, %.6f]  # kh, ks, ki\n"
                "  threshold: %.4f\n"
                "  closing_px: %d\n"
                "fingertip:\n"
                "  run_px: %d\n"
                "  width_m: %.4f\n"
                "  run_fraction: %.2f\n"
                "  window_px: %d\n"
                "  tip_direction: [%.4f, %.4f]\n"
                "  tip_inset_px: %.2f\n",
                source.c_str(), r.glovePixels, r.backgroundPixels, r.hitRate, r.falsePositiveRate, p.hue, p.saturation,
                p.intensity, p.kh, p.ks, p.ki, p.threshold, p.closingPx, tip.runPx, tip.widthM, tip.runFraction, tip.windowPx,
                tip.tipDirection.x(), tip.tipDirection.y(), tip.tipInsetPx);
  return buf;
}

CLI::App* addCalibrateColor(CLI::App& calibrate, CalibrateColorArgs& args) {
  CLI::App* cmd = calibrate.add_subcommand("color", "Estimate the glove's key colour from marked images");
  cmd->add_option("--image", args.images, "Image(s) showing the glove (PNG/JPEG, as the camera sees it)");
  cmd->add_option("--mask", args.masks, "Mask image(s), one per --image: >= 128 glove, 0 background, between: ignored");
  cmd->add_option("--rect", args.rect, "Glove rectangle in every image: x y width height (pixels)")->expected(4);
  cmd->add_option("--threshold", args.threshold, "Threshold t of the score")->capture_default_str()->check(finiteWithin(0.001, 1));
  cmd->add_option("--write", args.write, "Write the result as a vision YAML file (keeps its fingertip section)");
  cmd->add_option("--preview", args.preview, "Write the first image with the key region tinted (PNG)");
  cmd->add_flag("--json", args.json, "Print machine-readable figures");
  cmd->add_flag("--live", args.live,
                "From the rig's camera with a preview window (needs a display): trackbars kh ks ki t; "
                "space samples --rect, s saves to --write (or the config's vision file), q/Esc quits");
  cmd->add_option("--config", args.config, "--live: run config whose rig camera to open (default: the sim rig)");
  cmd->add_option("--keys", args.keys, "--live: press these keys, one every few frames, instead of the keyboard");
  return cmd;
}

int calibrateColor(const CalibrateColorArgs& args) {
  if (args.live) {
    if (!args.images.empty() || !args.masks.empty()) return usage("--live reads the camera: drop --image/--mask");
    return calibrateColorLive(args);
  }
  if (!args.config.empty() || !args.keys.empty()) return usage("--config and --keys go with --live");
  if (args.images.empty())
    return usage("pass --image FILE... with --rect or --mask, or --live for the camera with a preview window");
  if (args.rect.empty() == args.masks.empty()) return usage("pass exactly one of --rect and --mask");
  if (!args.masks.empty() && args.masks.size() != args.images.size())
    return usage("--mask needs one mask per --image (" + std::to_string(args.images.size()) + " images, " +
                 std::to_string(args.masks.size()) + " masks)");
  calibration::ColorSample sample;
  cv::Mat first;
  for (std::size_t i = 0; i < args.images.size(); ++i) {
    cv::Mat img = cv::imread(args.images[i], cv::IMREAD_COLOR);
    if (img.empty()) return usage(args.images[i] + ": cannot read the image");
    cv::Mat mask;
    if (!args.masks.empty()) {
      mask = cv::imread(args.masks[i], cv::IMREAD_GRAYSCALE);
      if (mask.empty()) return usage(args.masks[i] + ": cannot read the mask");
      if (mask.size() != img.size()) return usage(args.masks[i] + ": the mask's size differs from " + args.images[i]);
    } else {
      const calibration::PixelRect r{args.rect[0], args.rect[1], args.rect[2], args.rect[3]};
      if (auto s = calibration::checkRect(r, img.cols, img.rows); !s) return usage("--rect: " + args.images[i] + ": " + s.error().message);
      mask = cv::Mat(img.size(), CV_8U);
      calibration::markRectangle(viewOf(mask, PixelFormat::Gray8), r);
    }
    if (auto s = sample.add(viewOf(img, PixelFormat::Bgr8), viewOf(mask, PixelFormat::Gray8)); !s)
      return usage(args.images[i] + ": " + s.error().message);
    if (i == 0) first = img;
    std::fprintf(stderr, "\rimp calibrate color: %zu/%zu images read", i + 1, args.images.size());
  }
  std::fprintf(stderr, "\n");
  calibration::ColorCalibrationOptions options;
  options.threshold = args.threshold;
  auto result = calibration::calibrateColor(sample, options);
  if (!result) return usage(result.error().message);
  const vision::KeyColorParams& p = result->params;
  if (!args.preview.empty()) {
    cv::Mat shown = first.clone();
    for (int y = 0; y < shown.rows; ++y)
      for (int x = 0; x < shown.cols; ++x) {
        cv::Vec3b& px = shown.at<cv::Vec3b>(y, x);
        if (vision::isKeyReference(px[2], px[1], px[0], p)) px = cv::Vec3b(255, 0, 255);
      }
    if (auto s = files::writeImage(args.preview, shown); !s) return reportError(s.error(), kExitFailure);
  }
  const std::string yaml = visionYaml(*result, args.write, std::to_string(args.images.size()) + " image(s)");
  if (!args.write.empty()) {
    if (auto s = files::writeAtomically(args.write, yaml); !s) return reportError(s.error(), kExitFailure);
  }
  if (args.json) {
    using json::fixed;
    const json::Json j = {{"key_hsi", {fixed(p.hue, 4), fixed(p.saturation, 4), fixed(p.intensity, 4)}},
                          {"weights", {fixed(p.kh, 6), fixed(p.ks, 6), fixed(p.ki, 6)}},
                          {"threshold", fixed(p.threshold, 4)},
                          {"hit_rate", fixed(result->hitRate, 4)},
                          {"false_positive_rate", fixed(result->falsePositiveRate, 6)},
                          {"glove_pixels", result->glovePixels},
                          {"background_pixels", result->backgroundPixels}};
    std::printf("%s\n", json::formatJson(j, json::Layout::Block).c_str());
  } else {
    std::printf("%s", yaml.c_str());
    if (!args.write.empty()) std::printf("# written to %s\n", args.write.c_str());
  }
  return kExitOk;
}

}  // namespace imp::app
