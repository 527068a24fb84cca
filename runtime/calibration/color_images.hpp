#pragma once
// The headless key-colour calibration of `imp calibrate color` (dissertation 3.3.1): the
// glove's pixels marked in images by one rectangle or by masks, sampled; the estimate
// as the run config's `vision` file, as JSON, and tinted over the first image.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

#include "runtime/calibration/color_calibration.hpp"

namespace imp::calibration {

struct MarkedImages {
  std::vector<std::string> images;
  std::vector<std::string> masks;  // one per image: >= 128 glove, 0 background, between: ignored
  std::vector<int> rect;           // or x, y, width, height: glove pixels in every image
};

struct ImageSamples {
  ColorSample sample;
  cv::Mat first;  // the first image (BGR), for the preview
};

// Every image with its mask (or the rectangle) added to one sample; errors name the
// file (or --rect). `progress` (may be empty) after each image.
Result<ImageSamples> sampleMarkedImages(const MarkedImages& marked,
                                        const std::function<void(std::size_t done, std::size_t total)>& progress);

// `bgr` with the pixels the reference formula keys tinted magenta.
cv::Mat tintKey(const cv::Mat& bgr, const vision::KeyColorParams& params);

// The vision YAML for an estimate; `source` says what it came from ("3 image(s)", "2
// live sample(s)"). The fingertip section of the file at `keepFingertipOf`, if any, is
// carried over.
std::string visionYaml(const ColorCalibrationResult& r, const std::string& keepFingertipOf, const std::string& source);

// The estimate and its rates as JSON (`imp calibrate color --json`).
std::string colorCalibrationJson(const ColorCalibrationResult& r);

}  // namespace imp::calibration
