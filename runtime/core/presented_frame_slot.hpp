#pragma once
// The latest presented frame, for readers on other threads (the console's live view): the
// frame loop publishes every frame it hands out without ever waiting, a reader copies the
// newest whole frame when it likes and misses the ones in between. A TripleBuffer of
// owned copies (sized once, so publishing does not allocate after the first frame);
// readers take a small lock among themselves only, so any number of reader threads may
// call latest(). Nobody watching costs nothing: publish() copies only while a reader has
// asked within the last kWatchNs (the first latest() of a viewer finds nothing yet, the
// next frame is there).
//
//   PresentedFrameSlot slot;                          // owned by the composition root
//   slot.publish(frame);                              // the loop's thread
//   PresentedFrameCopy copy;                          // reader thread, reused
//   if (slot.latest(copy, lastIndexShown)) show(copy.left(), copy.right());
#include <cstdint>
#include <mutex>
#include <vector>

#include "runtime/core/presented_frame.hpp"
#include "runtime/core/triple_buffer.hpp"

namespace imp {

// An owned, tightly packed copy of a PresentedFrame.
struct PresentedFrameCopy {
  int width = 0, height = 0;  // per eye
  PixelFormat format = PixelFormat::Rgba8;
  std::vector<std::uint8_t> leftBytes, rightBytes;
  TimestampNs presentedNs = 0, captureNs = 0;
  std::uint64_t sequence = 0, index = 0;
  double timeS = 0;
  bool valid = false;  // false until the first frame

  ImageView left() { return view(leftBytes); }
  ImageView right() { return view(rightBytes); }
  // Copies `frame`'s pixels and times; reuses the vectors' memory.
  void assign(const PresentedFrame& frame);

 private:
  ImageView view(std::vector<std::uint8_t>& bytes) {
    const std::size_t stride = static_cast<std::size_t>(width) * static_cast<std::size_t>(bytesPerPixel(format));
    return ImageView{width, height, stride, format, bytes.data()};
  }
};

class PresentedFrameSlot {
 public:
  // The one writer (the frame loop's thread). Copies the frame; never waits for readers.
  void publish(const PresentedFrame& frame);
  // Any reader thread: true and `out` filled when a frame newer than `afterIndex` (a
  // PresentedFrame::index, or UINT64_MAX for "any") was published; false otherwise.
  bool latest(PresentedFrameCopy& out, std::uint64_t afterIndex = UINT64_MAX);
  std::uint64_t published() const { return published_.load(std::memory_order_acquire); }
  static constexpr TimestampNs kWatchNs = 2'000'000'000;

 private:
  TripleBuffer<PresentedFrameCopy> buffer_;
  std::atomic<std::uint64_t> published_{0};
  std::atomic<TimestampNs> lastAsked_{0};  // monotonic; 0 = never
  std::mutex readers_;  // TripleBuffer has one reader: the readers take turns
};

}  // namespace imp
