#pragma once
// Where OpenGL ES 3 drawing happens. A display that shows GL output itself (a window,
// the HMD through DRM/KMS) has one; for the others the composition root makes a
// headless one and the compositor reads its pixels back. A GL context belongs to one
// thread at a time: the thread that draws calls makeCurrent() first.
#include <string>

#include "hal/result.hpp"

namespace imp {

struct SurfaceSize {
  int width = 0;
  int height = 0;
};

class GpuSurface {
 public:
  virtual ~GpuSurface() = default;
  virtual Status makeCurrent() = 0;
  // Releases the context from the calling thread, so another thread may take it.
  virtual void releaseCurrent() = 0;
  // The default framebuffer's size; {0, 0} when headless (the compositor draws into its
  // own framebuffer objects then).
  virtual SurfaceSize size() const = 0;
  // Shows what was drawn into the default framebuffer; a no-op when headless.
  virtual Status swapBuffers() = 0;
  // For logs and stats.json, e.g. "EGL 1.5 surfaceless, llvmpipe (LLVM 15.0.6, 256 bits), OpenGL ES 3.2 Mesa".
  virtual std::string describe() const = 0;
};

}  // namespace imp
