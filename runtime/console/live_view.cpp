#include "runtime/console/live_view.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstring>
#include <thread>

namespace imp::console {
namespace {

// A page that stopped asking stops the copying after this long.
constexpr TimestampNs kWantedForNs = 3'000'000'000;

void copyRows(const ImageView& v, std::vector<std::uint8_t>& out) {
  const std::size_t row = static_cast<std::size_t>(v.width) * static_cast<std::size_t>(bytesPerPixel(v.format));
  out.resize(row * static_cast<std::size_t>(v.height));
  for (int y = 0; y < v.height; ++y) std::memcpy(out.data() + row * static_cast<std::size_t>(y), v.row(y), row);
}

cv::Mat asBgr(const std::vector<std::uint8_t>& px, int w, int h, PixelFormat f) {
  cv::Mat bgr;
  auto* data = const_cast<std::uint8_t*>(px.data());
  switch (f) {
    case PixelFormat::Bgr8: return cv::Mat(h, w, CV_8UC3, data).clone();
    case PixelFormat::Rgb8: cv::cvtColor(cv::Mat(h, w, CV_8UC3, data), bgr, cv::COLOR_RGB2BGR); return bgr;
    case PixelFormat::Rgba8: cv::cvtColor(cv::Mat(h, w, CV_8UC4, data), bgr, cv::COLOR_RGBA2BGR); return bgr;
    case PixelFormat::Gray8: cv::cvtColor(cv::Mat(h, w, CV_8UC1, data), bgr, cv::COLOR_GRAY2BGR); return bgr;
    case PixelFormat::Yuyv: cv::cvtColor(cv::Mat(h, w, CV_8UC2, data), bgr, cv::COLOR_YUV2BGR_YUYV); return bgr;
  }
  return bgr;
}

}  // namespace

FrameSlotLiveView::FrameSlotLiveView(double maxFps, int jpegQuality, double scale)
    : minIntervalNs_(static_cast<TimestampNs>(1e9 / maxFps)), quality_(jpegQuality), scale_(std::clamp(scale, 0.05, 1.0)) {}

void FrameSlotLiveView::offer(const CompositedFrame& frame) {
  offered_.fetch_add(1, std::memory_order_relaxed);
  const TimestampNs now = monotonicNowNs();
  if (now - wantedAt_.load(std::memory_order_relaxed) > kWantedForNs) return;
  // A frame a little early still counts: at 30 Hz a 15 fps cap takes every other frame.
  if (now - lastCopy_ < minIntervalNs_ * 9 / 10) return;
  const ImageView& l = frame.left;
  const ImageView& r = frame.right;
  if (l.empty() || r.empty() || l.width != r.width || l.height != r.height || l.format != r.format) return;
  Picture& p = slot_.back();
  p.width = l.width, p.height = l.height, p.format = l.format;
  copyRows(l, p.left);
  copyRows(r, p.right);
  p.seq = ++seq_;
  slot_.publish();
  published_.store(p.seq, std::memory_order_release);
  lastCopy_ = now;
  copied_.fetch_add(1, std::memory_order_relaxed);
}

std::optional<LiveJpeg> FrameSlotLiveView::encodeNewest() {
  std::lock_guard lock(readers_);
  if (slot_.refresh()) {
    const Picture& p = slot_.front();
    if (p.seq != encoded_.seq && !p.left.empty()) {
      cv::Mat left = asBgr(p.left, p.width, p.height, p.format), right = asBgr(p.right, p.width, p.height, p.format);
      if (scale_ < 1.0) {
        cv::resize(left, left, {}, scale_, scale_, cv::INTER_AREA);
        cv::resize(right, right, {}, scale_, scale_, cv::INTER_AREA);
      }
      cv::Mat both;
      cv::hconcat(left, right, both);
      std::vector<std::uint8_t> jpeg;
      cv::imencode(".jpg", both, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality_});
      encoded_ = {std::make_shared<const std::string>(jpeg.begin(), jpeg.end()), p.seq};
    }
  }
  if (!encoded_.bytes) return std::nullopt;
  return encoded_;
}

std::optional<LiveJpeg> FrameSlotLiveView::next(std::uint64_t after, std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  for (;;) {
    wantedAt_.store(monotonicNowNs(), std::memory_order_relaxed);
    if (published_.load(std::memory_order_acquire) > after)
      if (auto j = encodeNewest(); j && j->seq > after) return j;
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace imp::console
