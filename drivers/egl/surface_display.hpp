#pragma once
// What the X11 window and the KMS output share: a Display that owns an EGL window
// surface, hands it to the compositor as a GpuSurface, and shows a frame either by
// swapping (the compositor drew into framebuffer 0) or by drawing the frame's CPU
// images first. A backend adds its native window, its size and what a swap means.
#include <memory>
#include <string>

#include "drivers/egl/egl_context.hpp"
#include "drivers/egl/image_quads.hpp"
#include "hal/display.hpp"

namespace imp::drivers::egl {

class SurfaceDisplay : public Display {
 public:
  SurfaceDisplay(const SurfaceDisplay&) = delete;
  SurfaceDisplay& operator=(const SurfaceDisplay&) = delete;
  ~SurfaceDisplay() override;

  DeviceState state() const override { return life_.state(); }
  Status start() override { return life_.toRunning(); }
  Status stop() override { return life_.toStopped(); }
  Status present(const CompositedFrame& frame) override;
  GpuSurface* gpuSurface() override { return &gpu_; }

 protected:
  explicit SurfaceDisplay(std::string name) : life_(std::move(name)) {}

  // Takes the context and its window surface, sets the swap interval and notes the
  // GL description (both need the context current; it is released again after).
  Status attach(std::unique_ptr<EglContext> context, EGLSurface surface, bool vsync);
  // Destroys the GL side. Backends call it first in their destructor: the EGL surface
  // and display must go before the native window and display they were made from.
  void detach();

  // The size of framebuffer 0 now.
  virtual SurfaceSize drawableSize() const = 0;
  // Before a frame is shown: a closed window or a lost output is an error here.
  virtual Status checkOutput() { return {}; }
  // Shows the back buffer; the context is current. Default: eglSwapBuffers.
  virtual Status swap();
  // "X11 window on :0" - appended to the GL description in GpuSurface::describe().
  virtual std::string outputName() const = 0;

  EglContext& context() { return *context_; }
  EGLSurface eglSurface() const { return surface_; }
  std::string prefix() const { return "display '" + life_.name() + "': "; }

  Lifecycle life_;

 private:
  class Gpu final : public GpuSurface {
   public:
    explicit Gpu(SurfaceDisplay& owner) : owner_(owner) {}
    Status makeCurrent() override;
    void releaseCurrent() override;
    SurfaceSize size() const override { return owner_.drawableSize(); }
    Status swapBuffers() override;
    std::string describe() const override { return owner_.glDescription_ + " (" + owner_.outputName() + ")"; }

   private:
    SurfaceDisplay& owner_;
  };
  Status presentImages(const CompositedFrame& frame);

  std::unique_ptr<EglContext> context_;
  EGLSurface surface_ = EGL_NO_SURFACE;
  std::string glDescription_;
  std::unique_ptr<ImageQuads> quads_;  // made on the first frame that comes as CPU images
  Gpu gpu_{*this};
};

}  // namespace imp::drivers::egl
