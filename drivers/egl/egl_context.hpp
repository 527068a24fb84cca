#pragma once
// One EGL display + OpenGL ES 3 context, shared by the headless surface, the window
// display and the KMS display: they differ only in the native display they start from
// and the surface they draw into.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <string>

#include "hal/result.hpp"

namespace imp::drivers::egl {

const char* eglErrorName(EGLint error);
// "what: EGL_BAD_MATCH" from eglGetError().
Error eglFailure(const std::string& what, ErrorCode code = ErrorCode::Io);
bool hasExtension(const char* list, const char* name);

class EglContext {
 public:
  EglContext() = default;
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  ~EglContext();

  // Initialises `display` (from eglGetPlatformDisplay) and makes an ES 3 context whose
  // config suits `surfaceType` (EGL_PBUFFER_BIT, EGL_WINDOW_BIT). `nativeVisual`, when
  // not 0, must match the config's EGL_NATIVE_VISUAL_ID (GBM formats).
  Status open(EGLDisplay display, EGLint surfaceType, EGLint nativeVisual = 0);

  EGLDisplay display() const { return display_; }
  EGLConfig config() const { return config_; }
  EGLContext context() const { return context_; }
  Status makeCurrent(EGLSurface surface) const;
  void releaseCurrent() const;
  // "EGL 1.5, llvmpipe (LLVM 15.0.6, 256 bits), OpenGL ES 3.2 Mesa 22.3.6"; call when current.
  std::string describe() const;

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLConfig config_ = nullptr;
  EGLContext context_ = EGL_NO_CONTEXT;
  int major_ = 0, minor_ = 0;
};

}  // namespace imp::drivers::egl
