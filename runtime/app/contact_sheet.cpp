#include "runtime/app/contact_sheet.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/core/image_mat.hpp"

namespace imp::app {

ContactSheet::ContactSheet(std::uint64_t totalFrames, int count)
    : every_(std::max<std::uint64_t>(1, totalFrames / static_cast<std::uint64_t>(std::max(count, 1)))), count_(count) {}

void ContactSheet::offer(const CompositedFrame& frame, std::uint64_t index, double timeS) {
  if (frame.left.empty() || static_cast<int>(tiles_.size()) >= count_ || index % every_ != every_ / 2) return;
  cv::Mat left = toMat(frame.left), bgr;
  if (frame.left.format == PixelFormat::Rgba8) cv::cvtColor(left, bgr, cv::COLOR_RGBA2BGR);
  else if (frame.left.format == PixelFormat::Bgr8) bgr = left.clone();
  else return;
  cv::Mat tile;
  cv::resize(bgr, tile, cv::Size(bgr.cols / 2, bgr.rows / 2), 0, 0, cv::INTER_AREA);
  char label[64];
  std::snprintf(label, sizeof label, "frame %llu  t=%.2f s", static_cast<unsigned long long>(index), timeS);
  cv::rectangle(tile, cv::Rect(0, 0, tile.cols, 22), cv::Scalar(30, 30, 30), cv::FILLED);
  cv::putText(tile, label, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  tiles_.push_back(tile);
}

Status ContactSheet::write(const std::string& path) const {
  if (tiles_.empty()) return fail(ErrorCode::NotFound, path + ": no composited frames to put on the contact sheet");
  const int columns = std::min<int>(3, static_cast<int>(tiles_.size()));
  const int rows = (static_cast<int>(tiles_.size()) + columns - 1) / columns;
  cv::Mat sheet(rows * tiles_[0].rows, columns * tiles_[0].cols, CV_8UC3, cv::Scalar(0, 0, 0));
  for (std::size_t i = 0; i < tiles_.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    tiles_[i].copyTo(sheet(cv::Rect(c * tiles_[0].cols, r * tiles_[0].rows, tiles_[0].cols, tiles_[0].rows)));
  }
  try {
    if (cv::imwrite(path, sheet)) return {};
  } catch (const cv::Exception& e) {
    return fail(ErrorCode::Io, path + ": " + e.msg);
  }
  return fail(ErrorCode::Io, path + ": cannot write PNG");
}

}  // namespace imp::app
