#include "runtime/app/calibrate_color.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/calibration/color_calibration.hpp"
#include "runtime/config/yaml_loader.hpp"
#include "runtime/vision/fingertip_finder.hpp"

namespace imp::app {
namespace {

constexpr int kExitOk = 0, kExitFailure = 1, kExitUsage = 2;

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

std::string visionYaml(const calibration::ColorCalibrationResult& r, const vision::FingertipParams& tip,
                       std::size_t images) {
  const vision::KeyColorParams& p = r.params;
  char buf[1200];
  std::snprintf(buf, sizeof buf,
                "# Written by `imp calibrate color` from %zu image(s): %zu glove and %zu background pixels,\n"
                "# hit rate %.4f on the glove, false-positive rate %.6f on the background.\n"
                "segmentation:\n"
                "  key_hsi: [%.4f, %.4f, %.4f]  # hue (fraction of a turn), saturation, intensity\n"
                "  weights: [%.6f, %.6f, %.6f]  # kh, ks, ki\n"
                "  threshold: %.4f\n"
                "  closing_px: %d\n"
                "fingertip:\n"
                "  run_px: %d\n"
                "  window_px: %d\n"
                "  tip_direction: [%.4f, %.4f]\n"
                "  tip_inset_px: %.2f\n",
                images, r.glovePixels, r.backgroundPixels, r.hitRate, r.falsePositiveRate, p.hue, p.saturation,
                p.intensity, p.kh, p.ks, p.ki, p.threshold, p.closingPx, tip.runPx, tip.windowPx, tip.tipDirection.x(),
                tip.tipDirection.y(), tip.tipInsetPx);
  return buf;
}

}  // namespace

CLI::App* addCalibrateColor(CLI::App& calibrate, CalibrateColorArgs& args) {
  CLI::App* cmd = calibrate.add_subcommand("color", "Estimate the glove's key colour from marked images");
  cmd->add_option("--image", args.images, "Image(s) showing the glove (PNG/JPEG, as the camera sees it)");
  cmd->add_option("--mask", args.masks, "Mask image(s), one per --image: >= 128 glove, 0 background, between: ignored");
  cmd->add_option("--rect", args.rect, "Glove rectangle in every image: x y width height (pixels)")->expected(4);
  cmd->add_option("--threshold", args.threshold, "Threshold t of the score")->capture_default_str();
  cmd->add_option("--write", args.write, "Write the result as a vision YAML file (keeps its fingertip section)");
  cmd->add_option("--preview", args.preview, "Write the first image with the key region tinted (PNG)");
  cmd->add_flag("--json", args.json, "Print machine-readable figures");
  return cmd;
}

int calibrateColor(const CalibrateColorArgs& args) {
  if (args.images.empty())
    return usage("pass --image FILE... with --rect or --mask (live calibration from a camera with a preview "
                 "window is not implemented yet)");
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
      const cv::Rect r(args.rect[0], args.rect[1], args.rect[2], args.rect[3]);
      if (r.width <= 0 || r.height <= 0 || r.x < 0 || r.y < 0 || r.x + r.width > img.cols || r.y + r.height > img.rows)
        return usage("--rect " + std::to_string(r.x) + " " + std::to_string(r.y) + " " + std::to_string(r.width) + " " +
                     std::to_string(r.height) + " is not inside " + args.images[i] + " (" + std::to_string(img.cols) +
                     "x" + std::to_string(img.rows) + ")");
      mask = cv::Mat::zeros(img.size(), CV_8U);
      // The glove goes on outside the rectangle: a band around it (half its size)
      // is neither glove nor background, so the false-positive rate means the scene.
      const cv::Rect band = cv::Rect(r.x - r.width / 2, r.y - r.height / 2, 2 * r.width, 2 * r.height) &
                            cv::Rect(0, 0, img.cols, img.rows);
      mask(band).setTo(64);
      mask(r).setTo(255);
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
    if (!cv::imwrite(args.preview, shown)) return std::cerr << "imp: " << args.preview << ": cannot write\n", kExitFailure;
  }
  const std::string yaml = visionYaml(*result, existingFingertip(args.write), args.images.size());
  if (!args.write.empty()) {
    std::ofstream out(args.write, std::ios::trunc);
    out << yaml;
    if (!out) return std::cerr << "imp: " << args.write << ": cannot write\n", kExitFailure;
  }
  if (args.json) {
    std::printf("{\n  \"key_hsi\": [%.4f, %.4f, %.4f],\n  \"weights\": [%.6f, %.6f, %.6f],\n  \"threshold\": %.4f,\n"
                "  \"hit_rate\": %.4f,\n  \"false_positive_rate\": %.6f,\n  \"glove_pixels\": %zu,\n"
                "  \"background_pixels\": %zu\n}\n",
                p.hue, p.saturation, p.intensity, p.kh, p.ks, p.ki, p.threshold, result->hitRate,
                result->falsePositiveRate, result->glovePixels, result->backgroundPixels);
  } else {
    std::printf("%s", yaml.c_str());
    if (!args.write.empty()) std::printf("# written to %s\n", args.write.c_str());
  }
  return kExitOk;
}

}  // namespace imp::app
