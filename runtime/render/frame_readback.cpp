#include "runtime/render/frame_readback.hpp"

#include <cmath>
#include <memory>

#include "runtime/core/gl_program.hpp"

namespace imp::render {
namespace {

int scaledEven(int size, double scale) { return std::max(2, static_cast<int>(std::lround(size * scale / 2.0)) * 2); }

}  // namespace

Result<std::unique_ptr<FrameReadback>> FrameReadback::create(int eyeW, int eyeH, double scale) {
  if (!(scale > 0 && scale <= 1)) return fail(ErrorCode::InvalidArgument, "read-back: scale must be within (0, 1]");
  if (eyeW <= 0 || eyeH <= 0) return fail(ErrorCode::InvalidArgument, "read-back: the eye size must be positive");
  std::unique_ptr<FrameReadback> r(new FrameReadback(scaledEven(eyeW, scale), scaledEven(eyeH, scale)));
  if (auto s = r->init(); !s) return std::unexpected(s.error());
  return r;
}

Status FrameReadback::init() {
  glGenRenderbuffers(1, &colour_);
  glBindRenderbuffer(GL_RENDERBUFFER, colour_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, 2 * eyeW_, eyeH_);
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (!complete) return fail(ErrorCode::Unsupported, "read-back: the RGBA8 framebuffer is not complete");
  const auto bytes = static_cast<GLsizeiptr>(2 * eyeW_) * eyeH_ * 4;
  for (Buffer& b : buffers_) {
    glGenBuffers(1, &b.pbo);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, b.pbo);
    glBufferData(GL_PIXEL_PACK_BUFFER, bytes, nullptr, GL_STREAM_READ);
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  return glCheck("read-back: setting up");
}

FrameReadback::~FrameReadback() {
  release();
  for (Buffer& b : buffers_) {
    forget(b);
    glDeleteBuffers(1, &b.pbo);
  }
  glDeleteFramebuffers(1, &fbo_);
  glDeleteRenderbuffers(1, &colour_);
}

void FrameReadback::forget(Buffer& b) {
  if (b.fence != nullptr) glDeleteSync(b.fence);
  b.fence = nullptr;
}

Status FrameReadback::issue(GLuint source, int srcW, int srcH, bool bottomUp, const PresentedFrame& meta) {
  if (pending_ == kDepth) {  // the GPU has not finished the oldest copy in kDepth frames
    forget(buffers_[static_cast<std::size_t>(head_)]);
    --pending_;
    ++stats_.dropped;
  }
  Buffer& b = buffers_[static_cast<std::size_t>(head_)];
  glBindFramebuffer(GL_READ_FRAMEBUFFER, source);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_);
  // The destination's rows flipped when the source is bottom-up: memory gets row 0 at the top.
  glBlitFramebuffer(0, 0, srcW, srcH, 0, bottomUp ? eyeH_ : 0, 2 * eyeW_, bottomUp ? 0 : eyeH_, GL_COLOR_BUFFER_BIT,
                    GL_LINEAR);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, b.pbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, 2 * eyeW_, eyeH_, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);  // into the buffer: returns at once
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  b.fence = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, source);
  b.meta = meta;
  head_ = (head_ + 1) % kDepth;
  ++pending_;
  ++stats_.issued;
  return glCheck("read-back: frame " + std::to_string(meta.sequence));
}

std::optional<PresentedFrame> FrameReadback::collect(bool wait) {
  if (pending_ == 0 || mapped_ >= 0) return std::nullopt;
  const int oldest = (head_ - pending_ + kDepth) % kDepth;
  Buffer& b = buffers_[static_cast<std::size_t>(oldest)];
  // Timeout 0: a copy the GPU has not finished stays for a later frame.
  const GLenum state = wait ? glClientWaitSync(b.fence, GL_SYNC_FLUSH_COMMANDS_BIT, 1'000'000'000)
                            : glClientWaitSync(b.fence, 0, 0);
  if (state != GL_ALREADY_SIGNALED && state != GL_CONDITION_SATISFIED) return std::nullopt;
  forget(b);
  --pending_;
  glBindBuffer(GL_PIXEL_PACK_BUFFER, b.pbo);
  const auto bytes = static_cast<GLsizeiptr>(2 * eyeW_) * eyeH_ * 4;
  auto* data = static_cast<std::uint8_t*>(glMapBufferRange(GL_PIXEL_PACK_BUFFER, 0, bytes, GL_MAP_READ_BIT));
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  if (data == nullptr) return std::nullopt;
  mapped_ = oldest;
  ++stats_.delivered;
  PresentedFrame frame = b.meta;
  const std::size_t stride = static_cast<std::size_t>(2 * eyeW_) * 4;
  frame.left = ImageView{eyeW_, eyeH_, stride, PixelFormat::Rgba8, data};
  frame.right = ImageView{eyeW_, eyeH_, stride, PixelFormat::Rgba8, data + static_cast<std::size_t>(eyeW_) * 4};
  return frame;
}

void FrameReadback::release() {
  if (mapped_ < 0) return;
  glBindBuffer(GL_PIXEL_PACK_BUFFER, buffers_[static_cast<std::size_t>(mapped_)].pbo);
  glUnmapBuffer(GL_PIXEL_PACK_BUFFER);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  mapped_ = -1;
}

}  // namespace imp::render
