#pragma once
// `imp calibrate color`: key-colour calibration (dissertation 3.3.1), headless from
// images plus a rectangle or masks of glove pixels, or live (--live) from the rig's
// camera with a preview window: the mask over the camera image, trackbars for kh,
// ks, ki and t. Prints the estimate, its hit rate on the glove and false-positive
// rate on the background, and can write it as the run config's `vision` file.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "runtime/calibration/color_calibration.hpp"

namespace imp::app {

struct CalibrateColorArgs {
  std::vector<std::string> images;
  std::vector<std::string> masks;  // one per image: >= 128 glove, 0 background, between: ignored
  std::vector<int> rect;           // x, y, width, height: glove pixels in every image
  double threshold = 0.3;
  std::string write;               // vision YAML to (over)write
  std::string preview;             // PNG: the first image with the key region tinted
  bool json = false;
  bool live = false;
  std::string config;              // live: the run config whose rig camera to open
  std::string keys;                // live: scripted keys instead of the keyboard
};

CLI::App* addCalibrateColor(CLI::App& calibrate, CalibrateColorArgs& args);
int calibrateColor(const CalibrateColorArgs& args);
int calibrateColorLive(const CalibrateColorArgs& args);

}  // namespace imp::app
