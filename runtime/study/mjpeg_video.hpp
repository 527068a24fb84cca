#pragma once
// `video.codec: mjpeg`, the session video before issue 27: one Motion-JPEG AVI per eye
// (left.avi, right.avi) that ordinary players (not browsers) open. OpenCV's
// own MJPEG writer, which hands its data to the disk as it goes, so a killed session
// leaves a file that `imp recover-video` closes.
//
// Encoding runs on a thread of its own: the frame loop only copies the two images into
// one of a few recycled slots. With every slot still being encoded the frame is not
// recorded, and counted - the loop never waits for the disk.
#include <array>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <thread>

#include "hal/result.hpp"
#include "runtime/core/presented_frame.hpp"

namespace imp::study {

struct MjpegStats {
  std::uint64_t written = 0, dropped = 0;  // dropped: the encoder was behind
  std::string error;                       // the first write failure (recording then stops)
};

class MjpegVideo {
 public:
  // Files `dir`/left.avi and `dir`/right.avi, opened at the first frame (its size).
  MjpegVideo(std::string dir, double fps);
  ~MjpegVideo();
  MjpegVideo(const MjpegVideo&) = delete;
  MjpegVideo& operator=(const MjpegVideo&) = delete;

  // From the frame loop: copies the frame's eyes (RGBA, BGR or grey) into a free slot;
  // false: dropped (every slot still being encoded).
  bool offer(const PresentedFrame& frame);
  // Waits for the queued frames and closes both files (their index written).
  MjpegStats close();

 private:
  static constexpr int kSlots = 4;
  struct Slot {
    cv::Mat left, right;
    bool full = false;
  };
  void encodeLoop();
  bool openWriters(const cv::Size& size);

  std::string dir_;
  double fps_;
  std::array<Slot, kSlots> slots_;
  int head_ = 0, tail_ = 0;  // the loop fills head_, the encoder drains tail_
  std::mutex mutex_;
  std::condition_variable wake_;
  bool closing_ = false;
  MjpegStats stats_;
  std::unique_ptr<struct VideoWriters> writers_;
  std::thread encoder_;
};

}  // namespace imp::study
