#pragma once
// One encoder thread per stream (DESIGN: "encoder thread per stream -> crash-safe
// container (drops counted)"). The frame loop's thread offers each frame: its pixels are
// copied into one of `queue` recycled buffers and the thread is woken; with every buffer
// still waiting the frame is dropped and counted - the loop never waits for the encoder
// or the disk. The thread converts, encodes and writes (StreamEncoder).
#include <atomic>
#include <memory>
#include <semaphore>
#include <string>
#include <thread>
#include <vector>

#include "runtime/core/spsc_queue.hpp"
#include "runtime/media/stream_encoder.hpp"

namespace imp::media {

struct StreamStats {
  std::uint64_t offered = 0, written = 0, dropped = 0;  // dropped: the queue was full
  std::uint64_t bytes = 0;                              // of the file, once closed
  std::vector<double> encodeMs;                         // per frame, when asked for (the bench)
  std::string error;  // the first failure; the stream then writes nothing more
};

class EncoderThread {
 public:
  // The file is opened at once (its errors are the caller's); `keepTimes`: record each
  // frame's encode time in StreamStats::encodeMs.
  static Result<std::unique_ptr<EncoderThread>> start(const std::string& path, const VideoSettings& settings,
                                                      int width, int height, bool keepTimes = false);
  ~EncoderThread();
  EncoderThread(const EncoderThread&) = delete;
  EncoderThread& operator=(const EncoderThread&) = delete;

  // The producer (one thread). False: dropped (queue full, or the stream failed).
  bool offer(const ImageView& image, TimestampNs timestampNs);
  // Whether the next offer() finds a free buffer (only the producer takes them).
  bool ready() const { return !closed_ && !failed_.load(std::memory_order_acquire) && !free_.empty(); }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  // Encodes what is queued, closes the file; the stats. Idempotent.
  StreamStats close();

 private:
  struct Buffer {
    std::vector<std::uint8_t> bytes;
    ImageView view;
    TimestampNs timestampNs = 0;
  };
  EncoderThread(std::unique_ptr<StreamEncoder> encoder, int queue, bool keepTimes);
  void run();
  void encodeOne(Buffer& buffer);

  std::unique_ptr<StreamEncoder> encoder_;
  std::vector<Buffer> buffers_;
  SpscQueue<int> free_, filled_;  // buffer indices: the producer takes free ones, the thread filled ones
  std::counting_semaphore<1 << 20> wake_{0};
  std::atomic<bool> closing_{false}, failed_{false};
  std::atomic<std::uint64_t> dropped_{0};
  std::uint64_t offered_ = 0;
  bool keepTimes_;
  StreamStats stats_;  // the thread's until it is joined
  std::thread thread_;
  bool closed_ = false;
};

}  // namespace imp::media
