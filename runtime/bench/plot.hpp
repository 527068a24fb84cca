#pragma once
// Line plots as PNG (OpenCV drawing), for benchmark figures people would rather
// look at than read: several series over a shared x axis, log or linear y.
#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::bench {

struct Series {
  std::string label;
  std::vector<double> y;  // one value per x; NaN = no point
  unsigned colourBgr = 0x2060ff;
};

struct PlotSpec {
  std::string title, xLabel, yLabel;
  std::vector<double> x;
  std::vector<Series> series;
  bool logY = false;
};

// Draws the plots stacked vertically into one PNG.
Status writePlots(const std::string& path, const std::vector<PlotSpec>& plots);

}  // namespace imp::bench
