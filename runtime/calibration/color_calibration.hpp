#pragma once
// Key-colour calibration (dissertation 3.3.1): from pixels known to be glove (a
// rectangle or mask the user marked) and the pixels around them, estimate the key
// colour (Hs, Ss, Is) and suggest the weights kh, ks, ki and threshold t; report
// how much of the glove the result finds and how much background it takes for glove.
// A plain stage over images: `imp calibrate color` feeds it files (or a camera).
#include <cstdint>
#include <vector>

#include "hal/image.hpp"
#include "runtime/vision/hsi_segmenter.hpp"

namespace imp::calibration {

struct ColorSample {
  std::vector<std::uint8_t> glove;       // RGB triplets
  std::vector<std::uint8_t> background;  // RGB triplets
  // Adds the pixels of a Bgr8/Rgb8 image. Mask (Gray8, same size): >= 128 glove,
  // 0 background, values between are neither (a band where the glove may go on).
  Status add(const ImageView& image, const ImageView& mask);
};

struct ColorCalibrationOptions {
  double threshold = 0.3;         // t to use (the weights are scaled to it)
  double sigmas = 3.0;            // a glove pixel this many robust sigmas off on one axis scores t
  double maxFalsePositive = 1e-3; // widening stops when a step adds more false positives than this
  double targetHitRate = 0.97;    // the hit rate the weights are widened towards
};

struct ColorCalibrationResult {
  vision::KeyColorParams params;
  double hitRate = 0;            // glove sample pixels that the params mark as key
  double falsePositiveRate = 0;  // background pixels marked as key
  std::size_t glovePixels = 0, backgroundPixels = 0;
  int shrinkSteps = 0;           // times the weights were narrowed for the background's sake
  int widenSteps = 0;            // times they were widened towards the target hit rate
};

Result<ColorCalibrationResult> calibrateColor(const ColorSample& sample, const ColorCalibrationOptions& options = {});
// The rates of given parameters on a sample (after the user tuned them by hand).
ColorCalibrationResult evaluateColor(const ColorSample& sample, const vision::KeyColorParams& params);

}  // namespace imp::calibration
