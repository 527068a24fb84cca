#include "runtime/pipeline/contact_sheet.hpp"

#include <opencv2/imgproc.hpp>

#include "runtime/core/image_write.hpp"
#include "runtime/core/image_mat.hpp"

namespace imp::pipeline {

ContactSheet::ContactSheet(int count) : count_(static_cast<std::size_t>(std::max(count, 1))) {}

void ContactSheet::offer(const CompositedFrame& frame, std::uint64_t index, double timeS) {
  if (frame.left.empty() || offered_++ % stride_ != 0) return;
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
  kept_.push_back({index, tile});
  if (kept_.size() >= 2 * count_) {  // every other goes: what stays is every (2 stride)-th offered
    std::vector<Tile> half;
    for (std::size_t i = 0; i < kept_.size(); i += 2) half.push_back(std::move(kept_[i]));
    kept_ = std::move(half);
    stride_ *= 2;
  }
}

std::vector<const ContactSheet::Tile*> ContactSheet::shown() const {
  std::vector<const Tile*> out;
  const std::size_t n = std::min(count_, kept_.size());
  for (std::size_t i = 0; i < n; ++i)  // the first and the last kept, the others evenly between
    out.push_back(&kept_[n == 1 ? 0 : i * (kept_.size() - 1) / (n - 1)]);
  return out;
}

std::vector<std::uint64_t> ContactSheet::shownFrames() const {
  std::vector<std::uint64_t> frames;
  for (const Tile* t : shown()) frames.push_back(t->index);
  return frames;
}

Status ContactSheet::write(const std::string& path) const {
  const std::vector<const Tile*> tiles = shown();
  if (tiles.empty()) return fail(ErrorCode::NotFound, path + ": no composited frames to put on the contact sheet");
  const cv::Size size = tiles[0]->image.size();
  const int columns = std::min<int>(3, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  cv::Mat sheet(rows * size.height, columns * size.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    if (tiles[i]->image.size() == size) tiles[i]->image.copyTo(sheet(cv::Rect(c * size.width, r * size.height, size.width, size.height)));
  }
  return files::writeImage(path, sheet);
}

}  // namespace imp::pipeline
