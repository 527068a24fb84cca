#include "drivers/egl/surface_display.hpp"

namespace imp::drivers::egl {
namespace {

// Whatever context the calling thread had current: present() with CPU images borrows
// the thread for the display's context, and the compositor's own (headless) context
// must be current again afterwards, or its next frame draws nowhere.
class CurrentBinding {
 public:
  CurrentBinding()
      : display_(eglGetCurrentDisplay()),
        draw_(eglGetCurrentSurface(EGL_DRAW)),
        read_(eglGetCurrentSurface(EGL_READ)),
        context_(eglGetCurrentContext()) {}
  CurrentBinding(const CurrentBinding&) = delete;
  CurrentBinding& operator=(const CurrentBinding&) = delete;
  ~CurrentBinding() {
    if (context_ != EGL_NO_CONTEXT) eglMakeCurrent(display_, draw_, read_, context_);
    else if (ours_ != EGL_NO_DISPLAY) eglMakeCurrent(ours_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  // Call once `display`'s context was made current, so the destructor releases it when
  // nothing was current before.
  void took(EGLDisplay display) { ours_ = display; }

 private:
  EGLDisplay display_;
  EGLSurface draw_, read_;
  EGLContext context_;
  EGLDisplay ours_ = EGL_NO_DISPLAY;
};

}  // namespace

SurfaceDisplay::~SurfaceDisplay() { detach(); }

Status SurfaceDisplay::attach(std::unique_ptr<EglContext> context, EGLSurface surface, bool vsync) {
  context_ = std::move(context);
  surface_ = surface;
  CurrentBinding previous;
  if (auto s = context_->makeCurrent(surface_); !s) return withContext(s.error(), prefix());
  previous.took(context_->display());
  // Drivers may ignore the interval (Xvfb, some compositors); that is no error.
  eglSwapInterval(context_->display(), vsync ? 1 : 0);
  glDescription_ = context_->describe();
  return {};
}

void SurfaceDisplay::detach() {
  if (!context_) return;
  {
    CurrentBinding previous;
    if (surface_ != EGL_NO_SURFACE && context_->makeCurrent(surface_)) {
      previous.took(context_->display());
      quads_.reset();
    } else if (quads_) {
      quads_->forget();  // current on another thread: its objects die with the context
      quads_.reset();
    }
  }
  if (surface_ != EGL_NO_SURFACE) {
    context_->releaseCurrent();
    eglDestroySurface(context_->display(), surface_);
    surface_ = EGL_NO_SURFACE;
  }
  context_.reset();
}

Status SurfaceDisplay::swap() {
  if (!eglSwapBuffers(context_->display(), surface_)) {
    // EGL_BAD_SURFACE mostly means the surface is not current on the calling thread.
    return std::unexpected(eglFailure(prefix() + "eglSwapBuffers (is the display's surface current on this thread?)"));
  }
  return {};
}

Status SurfaceDisplay::present(const CompositedFrame& frame) {
  if (auto s = life_.require(DeviceState::Running, "present"); !s) return s;
  if (!context_) return fail(ErrorCode::InvalidState, prefix() + "has no GL surface");
  if (auto s = checkOutput(); !s) return s;
  if (frame.drawnOnSurface) return swap();
  return presentImages(frame);
}

Status SurfaceDisplay::presentImages(const CompositedFrame& frame) {
  CurrentBinding previous;
  if (auto s = context_->makeCurrent(surface_); !s) return withContext(s.error(), prefix());
  previous.took(context_->display());
  if (!quads_) {
    auto quads = ImageQuads::create();
    if (!quads) return withContext(quads.error(), prefix());
    quads_ = std::move(*quads);
  }
  if (auto s = quads_->draw(frame.left, frame.right, drawableSize()); !s) return withContext(s.error(), prefix());
  return swap();
}

Status SurfaceDisplay::Gpu::makeCurrent() {
  if (!owner_.context_) return fail(ErrorCode::InvalidState, owner_.prefix() + "has no GL surface");
  return owner_.context_->makeCurrent(owner_.surface_);
}

void SurfaceDisplay::Gpu::releaseCurrent() {
  if (owner_.context_) owner_.context_->releaseCurrent();
}

Status SurfaceDisplay::Gpu::swapBuffers() {
  if (!owner_.context_) return fail(ErrorCode::InvalidState, owner_.prefix() + "has no GL surface");
  if (auto s = owner_.checkOutput(); !s) return s;
  return owner_.swap();
}

}  // namespace imp::drivers::egl
