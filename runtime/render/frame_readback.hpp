#pragma once
// The compositor's asynchronous read-back of frames drawn on a display's own surface
// (egl-window, egl-kms), where nothing else would ever bring the pixels to memory
// (issue 27). Each frame: one blit of the drawn frame into a small framebuffer at the
// configured scale (flipped to row 0 at the top), one glReadPixels into a pixel-buffer
// object with a fence after it - no wait. A later frame maps the oldest buffer whose
// fence has signalled (GLES3: glMapBufferRange); one whose GPU work is not done yet is
// left for the next frame, and when all kDepth buffers are in flight the oldest is
// dropped and counted, so present() never waits for the copy.
#include <GLES3/gl3.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "hal/clock.hpp"
#include "hal/result.hpp"
#include "runtime/core/presented_frame.hpp"

namespace imp::render {

struct ReadbackStats {
  std::uint64_t issued = 0, delivered = 0, dropped = 0;  // dropped: GPU still busy with all buffers
};

class FrameReadback {
 public:
  static constexpr int kDepth = 3;  // buffers in flight: the copy is mapped one or two frames later

  // Each eye's read-back size is eyeW x eyeH times `scale` (0 < scale <= 1), even.
  // The calling thread's GL context must be current, now and for every call.
  static Result<std::unique_ptr<FrameReadback>> create(int eyeW, int eyeH, double scale);
  ~FrameReadback();
  FrameReadback(const FrameReadback&) = delete;
  FrameReadback& operator=(const FrameReadback&) = delete;

  // Queues the copy of what framebuffer `source` holds in (0, 0, srcW, srcH): both eyes
  // side by side; `bottomUp`: GL's default framebuffer (row 0 at the bottom).
  Status issue(GLuint source, int srcW, int srcH, bool bottomUp, const PresentedFrame& meta);
  // The oldest finished copy, mapped: views valid until release(). nullopt: none ready.
  // `wait` (only once the run is over): waits for the GPU to finish it, up to a second.
  std::optional<PresentedFrame> collect(bool wait = false);
  void release();
  const ReadbackStats& stats() const { return stats_; }
  int eyeWidth() const { return eyeW_; }
  int eyeHeight() const { return eyeH_; }

 private:
  struct Buffer {
    GLuint pbo = 0;
    GLsync fence = nullptr;
    PresentedFrame meta;
  };
  FrameReadback(int eyeW, int eyeH) : eyeW_(eyeW), eyeH_(eyeH) {}
  Status init();
  void forget(Buffer& b);

  int eyeW_, eyeH_;
  GLuint fbo_ = 0, colour_ = 0;
  std::array<Buffer, kDepth> buffers_{};
  int head_ = 0, pending_ = 0;  // the next buffer to fill; copies in flight, oldest at head_ - pending_
  int mapped_ = -1;
  ReadbackStats stats_;
};

}  // namespace imp::render
