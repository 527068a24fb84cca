#include "runtime/render/lcd_atlas.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imp::render {
namespace {

// Segments a..g of a seven-segment digit, as lit by each digit 0..9.
constexpr std::uint8_t kSegments[10] = {0x3f, 0x06, 0x5b, 0x4f, 0x66, 0x6d, 0x7d, 0x07, 0x7f, 0x6f};

void drawDigit(cv::Mat cell, int digit) {
  const int w = cell.cols, h = cell.rows, m = 4, t = 4;  // margin, segment thickness
  const int x0 = m, x1 = w - m, y0 = m, y1 = h - m, ym = h / 2;
  const cv::Rect segments[7] = {
      {x0 + t / 2, y0, x1 - x0 - t, t},                // a: top
      {x1 - t, y0 + t / 2, t, ym - y0 - t / 2},        // b: top right
      {x1 - t, ym + t / 2, t, y1 - ym - t},            // c: bottom right
      {x0 + t / 2, y1 - t, x1 - x0 - t, t},            // d: bottom
      {x0, ym + t / 2, t, y1 - ym - t},                // e: bottom left
      {x0, y0 + t / 2, t, ym - y0 - t / 2},            // f: top left
      {x0 + t / 2, ym - t / 2, x1 - x0 - t, t},        // g: middle
  };
  for (int s = 0; s < 7; ++s)
    if (kSegments[digit] & (1u << s)) cv::rectangle(cell, segments[s], cv::Scalar(255), cv::FILLED);
}

void drawIcon(cv::Mat cell, int icon) {
  const cv::Scalar ink(255);
  const cv::Point c(cell.cols / 2, cell.rows / 2);
  switch (icon) {
    case LcdAtlas::kIconTimer:  // a clock face with two hands
      cv::circle(cell, c, 9, ink, 2, cv::LINE_AA);
      cv::line(cell, c, c + cv::Point(0, -6), ink, 2, cv::LINE_AA);
      cv::line(cell, c, c + cv::Point(5, 0), ink, 2, cv::LINE_AA);
      break;
    case LcdAtlas::kIconWeigh: {  // a scale: pan on a trapezoid base
      const std::vector<cv::Point> base{{5, 30}, {19, 30}, {16, 20}, {8, 20}};
      cv::fillConvexPoly(cell, base, ink, cv::LINE_AA);
      cv::line(cell, {4, 14}, {20, 14}, ink, 2, cv::LINE_AA);
      cv::line(cell, {12, 14}, {12, 20}, ink, 2, cv::LINE_AA);
      break;
    }
    case LcdAtlas::kIconKnead:  // a dough hook
      cv::line(cell, {12, 6}, {12, 22}, ink, 2, cv::LINE_AA);
      cv::ellipse(cell, {8, 24}, {5, 6}, 0, 0, 180, ink, 2, cv::LINE_AA);
      cv::ellipse(cell, {16, 26}, {4, 5}, 0, 180, 360, ink, 2, cv::LINE_AA);
      break;
    case LcdAtlas::kIconReverse:  // a counter-clockwise arrow
      cv::ellipse(cell, c, {8, 8}, 0, 200, 500, ink, 2, cv::LINE_AA);
      cv::fillConvexPoly(cell, std::vector<cv::Point>{{2, 17}, {10, 17}, {6, 24}}, ink, cv::LINE_AA);
      break;
    default: break;
  }
}

}  // namespace

LcdAtlas::LcdAtlas() : coverage_(static_cast<std::size_t>(width()) * height(), 0) {
  cv::Mat atlas(height(), width(), CV_8UC1, coverage_.data());
  for (int cell = 0; cell < kCellCount; ++cell) {
    cv::Mat roi = atlas(cv::Rect(cell * kCellWidth, 0, kCellWidth, kCellHeight));
    if (cell <= 9) drawDigit(roi, cell);
    if (cell == kColon) {
      cv::circle(roi, {kCellWidth / 2, kCellHeight / 3}, 3, cv::Scalar(255), cv::FILLED, cv::LINE_AA);
      cv::circle(roi, {kCellWidth / 2, 2 * kCellHeight / 3}, 3, cv::Scalar(255), cv::FILLED, cv::LINE_AA);
    }
    if (cell >= kIconTimer) drawIcon(roi, cell);
  }
}

int LcdAtlas::digitCell(double value) {
  if (!std::isfinite(value)) return kBlank;
  const long digit = std::lround(value);
  return digit >= 0 && digit <= 9 ? static_cast<int>(digit) : kBlank;
}

int LcdAtlas::iconCell(int index, bool on) { return on ? kIconTimer + (index % 4) : kBlank; }

}  // namespace imp::render
