#pragma once
// Box plots (Tukey's): per group the median, the quartiles, whiskers to the farthest
// sample within 1.5 IQR of the box, the samples beyond as outliers and the mean as a
// marker - drawn with OpenCV into a PNG, the groups side by side.
#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::study {

struct BoxStats {
  double q1, median, q3;           // quartiles by the one quantile rule (core/sample_series.hpp)
  double whiskerLow, whiskerHigh;  // the farthest samples within 1.5 IQR of the box
  double mean;
  std::vector<double> outliers;
};

// NaN figures for no samples.
BoxStats boxStats(std::vector<double> samples);

struct BoxGroup {
  std::string label;
  std::vector<double> samples;
};

struct BoxPlotSpec {
  std::string title, xLabel, yLabel;
  std::vector<BoxGroup> groups;
};

// The PNG's bytes (cv::imencode), or an error.
Result<std::string> renderBoxPlot(const BoxPlotSpec& spec);

}  // namespace imp::study
