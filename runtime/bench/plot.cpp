#include "runtime/bench/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/core/image_write.hpp"

namespace imp::bench {
namespace {

constexpr int kWidth = 900, kHeight = 420, kLeft = 80, kRight = 190, kTop = 40, kBottom = 50;

cv::Scalar colour(unsigned bgr) { return cv::Scalar(bgr >> 16 & 0xff, bgr >> 8 & 0xff, bgr & 0xff); }

std::string label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

void drawPlot(cv::Mat& img, const PlotSpec& p) {
  const cv::Scalar ink(30, 30, 30), grid(220, 220, 220);
  double xmin = *std::min_element(p.x.begin(), p.x.end()), xmax = *std::max_element(p.x.begin(), p.x.end());
  double ymin = INFINITY, ymax = -INFINITY;
  for (const Series& s : p.series)
    for (double v : s.y)
      if (std::isfinite(v) && (!p.logY || v > 0)) ymin = std::min(ymin, v), ymax = std::max(ymax, v);
  if (!std::isfinite(ymin)) ymin = 0, ymax = 1;
  if (p.logY) ymin = std::log10(ymin), ymax = std::log10(ymax);
  if (ymax - ymin < 1e-12) ymax = ymin + 1;
  if (xmax - xmin < 1e-12) xmax = xmin + 1;
  const int w = kWidth - kLeft - kRight, h = kHeight - kTop - kBottom;
  auto X = [&](double x) { return kLeft + static_cast<int>((x - xmin) / (xmax - xmin) * w); };
  auto Y = [&](double y) {
    const double v = p.logY ? std::log10(std::max(y, 1e-300)) : y;
    return kTop + h - static_cast<int>((v - ymin) / (ymax - ymin) * h);
  };
  for (int i = 0; i <= 5; ++i) {
    const double fy = ymin + (ymax - ymin) * i / 5, fx = xmin + (xmax - xmin) * i / 5;
    const int yy = kTop + h - h * i / 5, xx = kLeft + w * i / 5;
    cv::line(img, {kLeft, yy}, {kLeft + w, yy}, grid);
    cv::line(img, {xx, kTop}, {xx, kTop + h}, grid);
    cv::putText(img, label(p.logY ? std::pow(10.0, fy) : fy), {5, yy + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink);
    cv::putText(img, label(fx), {xx - 10, kTop + h + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink);
  }
  cv::rectangle(img, {kLeft, kTop}, {kLeft + w, kTop + h}, ink);
  cv::putText(img, p.title, {kLeft, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, ink, 1, cv::LINE_AA);
  cv::putText(img, p.xLabel, {kLeft + w / 2 - 40, kHeight - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  cv::putText(img, p.yLabel + (p.logY ? " (log)" : ""), {kLeft, kTop - 5 + 0}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink);
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const Series& s = p.series[k];
    const cv::Scalar c = colour(s.colourBgr);
    for (std::size_t i = 1; i < s.y.size() && i < p.x.size(); ++i)
      if (std::isfinite(s.y[i - 1]) && std::isfinite(s.y[i]))
        cv::line(img, {X(p.x[i - 1]), Y(s.y[i - 1])}, {X(p.x[i]), Y(s.y[i])}, c, 2, cv::LINE_AA);
    const int ly = kTop + 20 + 22 * static_cast<int>(k);
    cv::line(img, {kLeft + w + 15, ly - 4}, {kLeft + w + 40, ly - 4}, c, 3, cv::LINE_AA);
    cv::putText(img, s.label, {kLeft + w + 45, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  }
}

}  // namespace

Status writePlots(const std::string& path, const std::vector<PlotSpec>& plots) {
  cv::Mat img(kHeight * static_cast<int>(plots.size()), kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < plots.size(); ++i) {
    if (plots[i].x.empty()) continue;
    cv::Mat panel = img(cv::Rect(0, kHeight * static_cast<int>(i), kWidth, kHeight));
    drawPlot(panel, plots[i]);
  }
  return files::writeImage(path, img);
}

}  // namespace imp::bench
