#include "runtime/calibration/color_calibration_live.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace imp::calibration {
namespace {

constexpr int kKeyEscape = 27;
constexpr std::uint8_t kGlove = 255, kNeither = 64;

}  // namespace

int weightToTrackbar(double k) {
  const double f = std::log(std::clamp(k, kWeightMin, kWeightMax) / kWeightMin) / std::log(kWeightMax / kWeightMin);
  return static_cast<int>(std::lround(f * kTrackbarSteps));
}

double trackbarToWeight(int position) {
  const double f = std::clamp(position, 0, kTrackbarSteps) / static_cast<double>(kTrackbarSteps);
  return kWeightMin * std::pow(kWeightMax / kWeightMin, f);
}

int thresholdToTrackbar(double t) {
  return std::clamp(static_cast<int>(std::lround(t * kTrackbarSteps)), 1, kTrackbarSteps);
}

double trackbarToThreshold(int position) {
  // t = 0 would mark every pixel: the bar's left end is the smallest t instead.
  return std::clamp(position, 1, kTrackbarSteps) / static_cast<double>(kTrackbarSteps);
}

TrackbarPositions toTrackbars(const vision::KeyColorParams& p) {
  return {weightToTrackbar(p.kh), weightToTrackbar(p.ks), weightToTrackbar(p.ki), thresholdToTrackbar(p.threshold)};
}

vision::KeyColorParams fromTrackbars(const vision::KeyColorParams& base, const TrackbarPositions& bars) {
  vision::KeyColorParams p = base;
  p.kh = trackbarToWeight(bars.kh);
  p.ks = trackbarToWeight(bars.ks);
  p.ki = trackbarToWeight(bars.ki);
  p.threshold = trackbarToThreshold(bars.t);
  return p;
}

Status checkRect(const PixelRect& r, int imageWidth, int imageHeight) {
  if (r.width > 0 && r.height > 0 && r.x >= 0 && r.y >= 0 && r.x + r.width <= imageWidth &&
      r.y + r.height <= imageHeight)
    return {};
  char buf[160];
  std::snprintf(buf, sizeof buf, "rectangle %d %d %d %d (x y width height) is not inside the %dx%d image", r.x, r.y,
                r.width, r.height, imageWidth, imageHeight);
  return fail(ErrorCode::InvalidArgument, buf);
}

void markRectangle(const ImageView& mask, const PixelRect& r) {
  const int bx0 = std::max(0, r.x - r.width / 2), by0 = std::max(0, r.y - r.height / 2);
  const int bx1 = std::min(mask.width, r.x + r.width + r.width / 2),
            by1 = std::min(mask.height, r.y + r.height + r.height / 2);
  for (int y = 0; y < mask.height; ++y) {
    std::uint8_t* row = mask.row(y);
    std::fill(row, row + mask.width, std::uint8_t{0});
    if (y < by0 || y >= by1) continue;
    std::fill(row + bx0, row + bx1, kNeither);
    if (y >= r.y && y < r.y + r.height) std::fill(row + r.x, row + r.x + r.width, kGlove);
  }
}

LiveColorCalibration::LiveColorCalibration(const vision::KeyColorParams& start, const PixelRect& rect,
                                           const ColorCalibrationOptions& options)
    : params_(start), rect_(rect), options_(options) {}

LiveColorCalibration::Action LiveColorCalibration::onKey(int key, const ImageView& frame) {
  switch (key) {
    case ' ': return sample(frame);
    case 's': case 'S': return Action::Save;
    case 'q': case 'Q': case kKeyEscape: return Action::Quit;
    default: return Action::None;
  }
}

LiveColorCalibration::Action LiveColorCalibration::sample(const ImageView& frame) {
  if (auto s = checkRect(rect_, frame.width, frame.height); !s) {
    lastError_ = s.error().message;
    return Action::SampleFailed;
  }
  std::vector<std::uint8_t> maskPixels(static_cast<std::size_t>(frame.width) * frame.height);
  const ImageView mask{frame.width, frame.height, static_cast<std::size_t>(frame.width), PixelFormat::Gray8,
                       maskPixels.data()};
  markRectangle(mask, rect_);
  // Into a copy: a frame that fails leaves the pool as it was.
  ColorSample pooled = pooled_;
  if (auto s = pooled.add(frame, mask); !s) {
    lastError_ = s.error().message;
    return Action::SampleFailed;
  }
  ColorCalibrationOptions options = options_;
  options.threshold = std::min(params_.threshold, 0.999);  // the user's t stays; the weights follow it
  auto result = calibrateColor(pooled, options);
  if (!result) {
    lastError_ = result.error().message;
    return Action::SampleFailed;
  }
  pooled_ = std::move(pooled);
  ++samples_;
  lastError_.clear();
  const int closing = params_.closingPx;
  params_ = result->params;
  params_.closingPx = closing;
  return Action::Sampled;
}

void LiveColorCalibration::onTrackbars(const TrackbarPositions& bars) {
  if (bars == toTrackbars(params_)) return;  // unchanged: keep the exact estimate, not its rounding
  params_ = fromTrackbars(params_, bars);
}

ColorCalibrationResult LiveColorCalibration::evaluation() const { return evaluateColor(pooled_, params_); }

std::string LiveColorCalibration::statusLine() const {
  char buf[200];
  if (!lastError_.empty()) {
    std::snprintf(buf, sizeof buf, "sample failed: %s", lastError_.c_str());
    return buf;
  }
  if (samples_ == 0) return "space: sample the rectangle   s: save   q: quit";
  const ColorCalibrationResult e = evaluation();
  std::snprintf(buf, sizeof buf, "%d sample(s): glove found %.1f%%, background taken %.3f%%   s: save   q: quit",
                samples_, 100 * e.hitRate, 100 * e.falsePositiveRate);
  return buf;
}

}  // namespace imp::calibration
