#include "runtime/study/box_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/core/sample_series.hpp"

namespace imp::study {
namespace {

constexpr int kHeight = 480, kMarginLeft = 90, kMarginRight = 30, kMarginTop = 56, kMarginBottom = 78;
constexpr int kSlotWidth = 150, kMinPlotWidth = 420;
constexpr double kNoSample = std::numeric_limits<double>::quiet_NaN();

const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kBox(235, 200, 150), kBoxEdge(150, 90, 30),
    kMedian(20, 20, 180), kMean(30, 140, 30), kOutlier(60, 60, 200);

// Ticks at 1, 2 or 5 times a power of ten, about six over the range.
double tickStep(double range) {
  const double raw = range / 6, power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * power) return m * power;
  return 10 * power;
}

std::string tickText(double v, double step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step))), v);
  return buf;
}

struct Frame {
  int left, top, width, height;
  double lo, hi;
  int y(double v) const { return top + height - static_cast<int>(std::lround((v - lo) / (hi - lo) * height)); }
};

// The y range over every sample, padded, so that no marker sits on the frame.
std::pair<double, double> valueRange(const BoxPlotSpec& spec) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const BoxGroup& g : spec.groups)
    for (double v : g.samples) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) return {0, 1};
  const double pad = hi > lo ? (hi - lo) * 0.08 : std::max(std::fabs(lo) * 0.1, 1.0);
  return {lo - pad, hi + pad};
}

void drawAxes(cv::Mat& img, const Frame& f, const BoxPlotSpec& spec) {
  const double step = tickStep(f.hi - f.lo);
  for (double v = std::ceil(f.lo / step) * step; v <= f.hi; v += step) {
    const int yy = f.y(v);
    cv::line(img, {f.left, yy}, {f.left + f.width, yy}, kGrid);
    const std::string text = tickText(v, step);
    int base = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &base);
    cv::putText(img, text, {f.left - 8 - size.width, yy + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.42, kInk, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {f.left, f.top}, {f.left + f.width, f.top + f.height}, kInk);
  cv::putText(img, spec.title, {f.left, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.62, kInk, 1, cv::LINE_AA);
  int base = 0;
  const cv::Size xSize = cv::getTextSize(spec.xLabel, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &base);
  cv::putText(img, spec.xLabel, {f.left + (f.width - xSize.width) / 2, kHeight - 14}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              kInk, 1, cv::LINE_AA);
  // OpenCV draws text horizontally only: the y label is drawn apart and turned.
  const cv::Size ySize = cv::getTextSize(spec.yLabel, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &base);
  cv::Mat label(ySize.height + base + 4, ySize.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(label, spec.yLabel, {2, ySize.height + 2}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1, cv::LINE_AA);
  cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int top = std::max(0, f.top + (f.height - label.rows) / 2);
  const int rows = std::min(label.rows, img.rows - top);
  label(cv::Rect(0, 0, label.cols, rows)).copyTo(img(cv::Rect(8, top, label.cols, rows)));
}

void drawLegend(cv::Mat& img, const Frame& f) {
  const int x = f.left + 6, y = f.top - 10;  // under the title, above the frame
  cv::drawMarker(img, {x, y - 4}, kMean, cv::MARKER_DIAMOND, 10, 2, cv::LINE_AA);
  cv::putText(img, "mean", {x + 10, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  cv::circle(img, {x + 62, y - 4}, 4, kOutlier, 1, cv::LINE_AA);
  cv::putText(img, "outlier", {x + 70, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  cv::putText(img, "whiskers: 1.5 IQR", {x + 130, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
}

void drawBox(cv::Mat& img, const Frame& f, int centre, const BoxGroup& g) {
  // The group's name, and under it its n: a long name beside the next one's would run into it.
  const std::string count = "n=" + std::to_string(g.samples.size());
  int base = 0;
  for (auto [text, dy] : {std::pair{&g.label, 22}, std::pair{&count, 40}}) {
    const cv::Size size = cv::getTextSize(*text, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &base);
    cv::putText(img, *text, {centre - size.width / 2, f.top + f.height + dy}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kInk, 1,
                cv::LINE_AA);
  }
  if (g.samples.empty()) {
    cv::putText(img, "no data", {centre - 28, f.top + f.height / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kInk, 1,
                cv::LINE_AA);
    return;
  }
  const BoxStats s = boxStats(g.samples);
  const int half = kSlotWidth / 4, cap = kSlotWidth / 8;
  cv::line(img, {centre, f.y(s.whiskerLow)}, {centre, f.y(s.q1)}, kInk, 1, cv::LINE_AA);
  cv::line(img, {centre, f.y(s.q3)}, {centre, f.y(s.whiskerHigh)}, kInk, 1, cv::LINE_AA);
  cv::line(img, {centre - cap, f.y(s.whiskerLow)}, {centre + cap, f.y(s.whiskerLow)}, kInk, 1, cv::LINE_AA);
  cv::line(img, {centre - cap, f.y(s.whiskerHigh)}, {centre + cap, f.y(s.whiskerHigh)}, kInk, 1, cv::LINE_AA);
  const cv::Rect box(cv::Point(centre - half, f.y(s.q3)), cv::Point(centre + half, f.y(s.q1) + 1));
  cv::rectangle(img, box, kBox, cv::FILLED);
  cv::rectangle(img, box, kBoxEdge, 1);
  cv::line(img, {centre - half, f.y(s.median)}, {centre + half, f.y(s.median)}, kMedian, 3);
  cv::drawMarker(img, {centre, f.y(s.mean)}, kMean, cv::MARKER_DIAMOND, 12, 2, cv::LINE_AA);
  for (double v : s.outliers) cv::circle(img, {centre, f.y(v)}, 4, kOutlier, 1, cv::LINE_AA);
}

}  // namespace

BoxStats boxStats(std::vector<double> samples) {
  if (samples.empty()) return {kNoSample, kNoSample, kNoSample, kNoSample, kNoSample, kNoSample, {}};
  std::sort(samples.begin(), samples.end());
  BoxStats s{quantileOfSorted(samples, 0.25), quantileOfSorted(samples, 0.5), quantileOfSorted(samples, 0.75), 0, 0, 0, {}};
  const double reach = 1.5 * (s.q3 - s.q1);
  s.whiskerLow = s.q1, s.whiskerHigh = s.q3;
  double sum = 0;
  for (double v : samples) {
    sum += v;
    if (v < s.q1 - reach || v > s.q3 + reach) {
      s.outliers.push_back(v);
      continue;
    }
    s.whiskerLow = std::min(s.whiskerLow, v);
    s.whiskerHigh = std::max(s.whiskerHigh, v);
  }
  s.mean = sum / static_cast<double>(samples.size());
  return s;
}

Result<std::string> renderBoxPlot(const BoxPlotSpec& spec) {
  // Wide enough for the widest group name in each slot and for the whole title.
  int base = 0, slotWidth = kSlotWidth;
  for (const BoxGroup& g : spec.groups)
    slotWidth = std::max(slotWidth, cv::getTextSize(g.label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &base).width + 20);
  const int plotWidth = std::max(kMinPlotWidth, slotWidth * static_cast<int>(spec.groups.size()));
  const int titleWidth = cv::getTextSize(spec.title, cv::FONT_HERSHEY_SIMPLEX, 0.62, 1, &base).width;
  const int width = std::max(kMarginLeft + plotWidth + kMarginRight, kMarginLeft + titleWidth + 20);
  cv::Mat img(kHeight, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto [lo, hi] = valueRange(spec);
  const Frame frame{kMarginLeft, kMarginTop, plotWidth, kHeight - kMarginTop - kMarginBottom, lo, hi};
  drawAxes(img, frame, spec);
  drawLegend(img, frame);
  const int slot = plotWidth / std::max<int>(1, static_cast<int>(spec.groups.size()));
  for (std::size_t i = 0; i < spec.groups.size(); ++i)
    drawBox(img, frame, kMarginLeft + slot * static_cast<int>(i) + slot / 2, spec.groups[i]);
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png)) return fail(ErrorCode::Internal, spec.title + ": PNG encoding failed");
  return std::string(png.begin(), png.end());
}

}  // namespace imp::study
