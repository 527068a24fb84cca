#pragma once
// The console's live view (issue 28): both eyes as one JPEG, from a latest-value slot. The
// frame loop offers each frame and never waits: a frame is copied into the slot only while
// some page asked for pictures in the last seconds and at most `maxFps` times a second, and a
// frame nobody took is overwritten by the next. The JPEG is encoded on the HTTP thread that
// asks, once per new frame however many pages watch.
//
// `LiveViewSource` is what the console reads; `FrameSlotLiveView` is fed today from the frame
// loop's onPresented hook. A compositor read-back with its own latest-value slot of presented
// frames plugs in as another LiveViewSource.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "hal/display.hpp"
#include "runtime/core/triple_buffer.hpp"

namespace imp::console {

struct LiveJpeg {
  std::shared_ptr<const std::string> bytes;  // shared by every page that gets this frame
  std::uint64_t seq = 0;                      // increases with each new frame
};

class LiveViewSource {
 public:
  virtual ~LiveViewSource() = default;
  // A frame newer than `after`, waiting up to `wait` for one; nullopt when none came.
  virtual std::optional<LiveJpeg> next(std::uint64_t after, std::chrono::milliseconds wait) = 0;
};

class FrameSlotLiveView : public LiveViewSource {
 public:
  // `scale` (0, 1]: of each eye's size in the JPEG, applied on the HTTP thread as it encodes -
  // the loop copies the frame as it is; half size costs that thread a quarter of the encoding.
  explicit FrameSlotLiveView(double maxFps = 15, int jpegQuality = 75, double scale = 1.0);
  // The frame loop's thread: copies the frame in when wanted, else returns at once.
  void offer(const CompositedFrame& frame);
  std::optional<LiveJpeg> next(std::uint64_t after, std::chrono::milliseconds wait) override;

  std::uint64_t offered() const { return offered_.load(std::memory_order_relaxed); }
  std::uint64_t copied() const { return copied_.load(std::memory_order_relaxed); }

 private:
  struct Picture {
    int width = 0, height = 0;  // of each eye
    PixelFormat format = PixelFormat::Rgb8;
    std::vector<std::uint8_t> left, right;  // tightly packed rows
    std::uint64_t seq = 0;
  };
  std::optional<LiveJpeg> encodeNewest();

  const TimestampNs minIntervalNs_;
  const int quality_;
  const double scale_;
  TripleBuffer<Picture> slot_;
  std::atomic<std::uint64_t> published_{0};  // seq of the newest frame in the slot
  std::atomic<TimestampNs> wantedAt_{0};     // when a page last asked
  TimestampNs lastCopy_ = 0;                 // the loop's thread only
  std::uint64_t seq_ = 0;                    // the loop's thread only
  std::atomic<std::uint64_t> offered_{0}, copied_{0};
  std::mutex readers_;  // the slot's one reader side, shared by the HTTP threads
  LiveJpeg encoded_;
};

}  // namespace imp::console
