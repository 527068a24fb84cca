#include "runtime/media/encoder_thread.hpp"

#include <cstring>

namespace imp::media {

Result<std::unique_ptr<EncoderThread>> EncoderThread::start(const std::string& path, const VideoSettings& settings,
                                                            int width, int height, bool keepTimes) {
  auto encoder = StreamEncoder::open(path, settings, width, height);
  if (!encoder) return std::unexpected(encoder.error());
  std::unique_ptr<EncoderThread> t(new EncoderThread(std::move(*encoder), settings.queue, keepTimes));
  t->thread_ = std::thread([p = t.get()] { p->run(); });
  return t;
}

EncoderThread::EncoderThread(std::unique_ptr<StreamEncoder> encoder, int queue, bool keepTimes)
    : encoder_(std::move(encoder)), buffers_(static_cast<std::size_t>(queue)), free_(static_cast<std::size_t>(queue)),
      filled_(static_cast<std::size_t>(queue)), keepTimes_(keepTimes) {
  for (int i = 0; i < queue; ++i) free_.tryPush(i);
}

EncoderThread::~EncoderThread() { close(); }

bool EncoderThread::offer(const ImageView& image, TimestampNs timestampNs) {
  ++offered_;
  int index = -1;
  if (closed_ || failed_.load(std::memory_order_acquire) || image.empty() || !free_.tryPop(index)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  Buffer& b = buffers_[static_cast<std::size_t>(index)];
  const std::size_t row = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(bytesPerPixel(image.format));
  b.bytes.resize(row * static_cast<std::size_t>(image.height));  // allocates on a buffer's first frame only
  for (int y = 0; y < image.height; ++y) std::memcpy(b.bytes.data() + row * static_cast<std::size_t>(y), image.row(y), row);
  b.view = ImageView{image.width, image.height, row, image.format, b.bytes.data()};
  b.timestampNs = timestampNs;
  filled_.tryPush(index);  // cannot fail: there are as many slots as buffers
  wake_.release();
  return true;
}

void EncoderThread::encodeOne(Buffer& b) {
  const TimestampNs t0 = monotonicNowNs();
  if (auto s = encoder_->encode(b.view, b.timestampNs); !s) {
    stats_.error = s.error().message;
    failed_.store(true, std::memory_order_release);
    return;
  }
  ++stats_.written;
  if (keepTimes_) stats_.encodeMs.push_back(static_cast<double>(monotonicNowNs() - t0) * 1e-6);
}

void EncoderThread::run() {
  for (;;) {
    wake_.acquire();
    int index = -1;
    if (!filled_.tryPop(index)) {
      if (closing_.load(std::memory_order_acquire)) return;
      continue;
    }
    if (!failed_.load(std::memory_order_acquire)) encodeOne(buffers_[static_cast<std::size_t>(index)]);
    free_.tryPush(index);
  }
}

StreamStats EncoderThread::close() {
  if (closed_) return stats_;
  closed_ = true;
  closing_.store(true, std::memory_order_release);
  wake_.release();  // one more wake than frames: the thread sees the queue empty and ends
  if (thread_.joinable()) thread_.join();
  auto done = encoder_->close();
  if (done) stats_.bytes = done->bytes;
  else if (stats_.error.empty()) stats_.error = done.error().message;
  stats_.offered = offered_;
  stats_.dropped = dropped_.load();
  return stats_;
}

}  // namespace imp::media
