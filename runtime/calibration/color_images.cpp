#include "runtime/calibration/color_images.hpp"

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "runtime/calibration/color_calibration_live.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/vision/fingertip_finder.hpp"
#include "runtime/vision/hsi_segmenter.hpp"

namespace imp::calibration {
namespace {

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

// Image `i`'s glove mask: its mask file, or the rectangle marked.
Result<cv::Mat> maskOf(const MarkedImages& marked, std::size_t i, const cv::Mat& img) {
  if (!marked.masks.empty()) {
    cv::Mat mask = cv::imread(marked.masks[i], cv::IMREAD_GRAYSCALE);
    if (mask.empty()) return fail(ErrorCode::InvalidArgument, marked.masks[i] + ": cannot read the mask");
    if (mask.size() != img.size())
      return fail(ErrorCode::InvalidArgument, marked.masks[i] + ": the mask's size differs from " + marked.images[i]);
    return mask;
  }
  const PixelRect r{marked.rect[0], marked.rect[1], marked.rect[2], marked.rect[3]};
  if (auto s = checkRect(r, img.cols, img.rows); !s)
    return fail(ErrorCode::InvalidArgument, "--rect: " + marked.images[i] + ": " + s.error().message);
  cv::Mat mask(img.size(), CV_8U);
  markRectangle(viewOf(mask, PixelFormat::Gray8), r);
  return mask;
}

}  // namespace

Result<ImageSamples> sampleMarkedImages(const MarkedImages& marked,
                                        const std::function<void(std::size_t done, std::size_t total)>& progress) {
  ImageSamples out;
  for (std::size_t i = 0; i < marked.images.size(); ++i) {
    cv::Mat img = cv::imread(marked.images[i], cv::IMREAD_COLOR);
    if (img.empty()) return fail(ErrorCode::InvalidArgument, marked.images[i] + ": cannot read the image");
    auto mask = maskOf(marked, i, img);
    if (!mask) return std::unexpected(mask.error());
    if (auto s = out.sample.add(viewOf(img, PixelFormat::Bgr8), viewOf(*mask, PixelFormat::Gray8)); !s)
      return fail(ErrorCode::InvalidArgument, marked.images[i] + ": " + s.error().message);
    if (i == 0) out.first = img;
    if (progress) progress(i + 1, marked.images.size());
  }
  return out;
}

cv::Mat tintKey(const cv::Mat& bgr, const vision::KeyColorParams& p) {
  cv::Mat shown = bgr.clone();
  for (int y = 0; y < shown.rows; ++y)
    for (int x = 0; x < shown.cols; ++x) {
      cv::Vec3b& px = shown.at<cv::Vec3b>(y, x);
      if (vision::isKeyReference(px[2], px[1], px[0], p)) px = cv::Vec3b(255, 0, 255);
    }
  return shown;
}

std::string visionYaml(const ColorCalibrationResult& r, const std::string& keepFingertipOf, const std::string& source) {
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

std::string colorCalibrationJson(const ColorCalibrationResult& r) {
  using json::fixed;
  const vision::KeyColorParams& p = r.params;
  const json::Json j = {{"key_hsi", {fixed(p.hue, 4), fixed(p.saturation, 4), fixed(p.intensity, 4)}},
                        {"weights", {fixed(p.kh, 6), fixed(p.ks, 6), fixed(p.ki, 6)}},
                        {"threshold", fixed(p.threshold, 4)},
                        {"hit_rate", fixed(r.hitRate, 4)},
                        {"false_positive_rate", fixed(r.falsePositiveRate, 6)},
                        {"glove_pixels", r.glovePixels},
                        {"background_pixels", r.backgroundPixels}};
  return json::formatJson(j, json::Layout::Block);
}

}  // namespace imp::calibration
