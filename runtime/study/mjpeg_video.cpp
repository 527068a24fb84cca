#include "runtime/study/mjpeg_video.hpp"

#include <optional>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "runtime/core/file_write.hpp"
#include "runtime/core/image_mat.hpp"

namespace imp::study {

// Each eye's file a new one of our own (file_write.hpp), which the writer opens at its
// temporary name and which then replaces what is at left.avi - a link too, not its target.
struct VideoWriters {
  std::optional<files::NewFile> leftFile, rightFile;
  cv::VideoWriter left, right;
};

MjpegVideo::MjpegVideo(std::string dir, double fps)
    : dir_(std::move(dir)), fps_(fps), writers_(std::make_unique<VideoWriters>()) {
  encoder_ = std::thread([this] { encodeLoop(); });
}

MjpegVideo::~MjpegVideo() { close(); }

namespace {

// The eye as 8-bit BGR, which the MJPEG writer takes, into `out` (reused).
bool toBgr(const ImageView& view, cv::Mat& out) {
  if (view.empty()) return false;
  const cv::Mat src = toMat(view);
  switch (view.format) {
    case PixelFormat::Rgba8: cv::cvtColor(src, out, cv::COLOR_RGBA2BGR); return true;
    case PixelFormat::Rgb8: cv::cvtColor(src, out, cv::COLOR_RGB2BGR); return true;
    case PixelFormat::Gray8: cv::cvtColor(src, out, cv::COLOR_GRAY2BGR); return true;
    case PixelFormat::Bgr8: src.copyTo(out); return true;
    default: return false;
  }
}

}  // namespace

bool MjpegVideo::offer(const PresentedFrame& frame) {
  std::unique_lock lock(mutex_);
  if (closing_ || !stats_.error.empty()) return false;
  Slot& slot = slots_[static_cast<std::size_t>(head_)];
  if (slot.full) {
    ++stats_.dropped;
    return false;
  }
  lock.unlock();  // the encoder never touches a slot that is not full
  const bool ok = toBgr(frame.left, slot.left) && toBgr(frame.right, slot.right);
  lock.lock();
  if (!ok) {
    ++stats_.dropped;  // no pixels to record
    return false;
  }
  slot.full = true;
  head_ = (head_ + 1) % kSlots;
  wake_.notify_one();
  return true;
}

bool MjpegVideo::openWriters(const cv::Size& size) {
  const int fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  auto left = files::NewFile::createUnplaced(dir_ + "/left.avi");
  if (!left) return stats_.error = left.error().message, false;
  auto right = files::NewFile::createUnplaced(dir_ + "/right.avi");
  if (!right) return stats_.error = right.error().message, false;
  writers_->leftFile.emplace(std::move(*left));
  writers_->rightFile.emplace(std::move(*right));
  try {
    writers_->left.open(writers_->leftFile->openPath(), cv::CAP_OPENCV_MJPEG, fourcc, fps_, size, true);
    writers_->right.open(writers_->rightFile->openPath(), cv::CAP_OPENCV_MJPEG, fourcc, fps_, size, true);
  } catch (const cv::Exception& e) {
    stats_.error = dir_ + ": " + e.msg;
    return false;
  }
  if (!writers_->left.isOpened() || !writers_->right.isOpened())
    return stats_.error = dir_ + "/left.avi, right.avi: cannot open for writing (Motion-JPEG AVI)", false;
  for (auto* file : {&writers_->leftFile, &writers_->rightFile})
    if (auto s = (*file)->place(); !s) return stats_.error = s.error().message, false;
  return true;
}

void MjpegVideo::encodeLoop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return closing_ || slots_[static_cast<std::size_t>(tail_)].full; });
    Slot& slot = slots_[static_cast<std::size_t>(tail_)];
    if (!slot.full) return;  // closing, and everything queued is written
    lock.unlock();
    bool ok = writers_->left.isOpened() || openWriters(slot.left.size());
    if (ok) {
      writers_->left.write(slot.left);
      writers_->right.write(slot.right);
    }
    lock.lock();
    if (ok) ++stats_.written;
    slot.full = false;
    tail_ = (tail_ + 1) % kSlots;
  }
}

MjpegStats MjpegVideo::close() {
  {
    std::lock_guard lock(mutex_);
    if (closing_ && !encoder_.joinable()) return stats_;
    closing_ = true;
  }
  wake_.notify_one();
  if (encoder_.joinable()) encoder_.join();
  writers_->left.release();
  writers_->right.release();
  return stats_;
}

}  // namespace imp::study
