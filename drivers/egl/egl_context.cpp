#include "drivers/egl/egl_context.hpp"

#include <GLES3/gl3.h>

#include <cstring>
#include <vector>

namespace imp::drivers::egl {

const char* eglErrorName(EGLint error) {
  switch (error) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "unknown EGL error";
  }
}

Error eglFailure(const std::string& what, ErrorCode code) {
  return Error{code, what + ": " + eglErrorName(eglGetError())};
}

bool hasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

EglContext::~EglContext() {
  if (display_ == EGL_NO_DISPLAY) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

Status EglContext::open(EGLDisplay display, EGLint surfaceType, EGLint nativeVisual) {
  if (display == EGL_NO_DISPLAY) return std::unexpected(eglFailure("no EGL display", ErrorCode::Disconnected));
  if (!eglInitialize(display, &major_, &minor_)) return std::unexpected(eglFailure("eglInitialize", ErrorCode::Disconnected));
  display_ = display;
  if (!eglBindAPI(EGL_OPENGL_ES_API)) return std::unexpected(eglFailure("eglBindAPI(OpenGL ES)"));
  const EGLint attributes[] = {EGL_SURFACE_TYPE, surfaceType, EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT,
                               EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_NONE};
  EGLint count = 0;
  if (!eglChooseConfig(display, attributes, nullptr, 0, &count) || count == 0)
    return fail(ErrorCode::Unsupported, "EGL has no OpenGL ES 3 config with RGB8 and a 24-bit depth buffer");
  std::vector<EGLConfig> configs(static_cast<std::size_t>(count));
  eglChooseConfig(display, attributes, configs.data(), count, &count);
  config_ = configs[0];
  if (nativeVisual != 0) {
    config_ = nullptr;
    for (EGLConfig c : configs) {
      EGLint id = 0;
      if (eglGetConfigAttrib(display, c, EGL_NATIVE_VISUAL_ID, &id) && id == nativeVisual) {
        config_ = c;
        break;
      }
    }
    if (config_ == nullptr) return fail(ErrorCode::Unsupported, "no EGL config matches the native visual");
  }
  const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
  context_ = eglCreateContext(display, config_, EGL_NO_CONTEXT, contextAttributes);
  if (context_ == EGL_NO_CONTEXT) return std::unexpected(eglFailure("eglCreateContext(OpenGL ES 3.0)", ErrorCode::Unsupported));
  return {};
}

Status EglContext::makeCurrent(EGLSurface surface) const {
  if (!eglMakeCurrent(display_, surface, surface, context_)) return std::unexpected(eglFailure("eglMakeCurrent"));
  return {};
}

void EglContext::releaseCurrent() const { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

std::string EglContext::describe() const {
  auto str = [](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return std::string(s != nullptr ? s : "?");
  };
  return "EGL " + std::to_string(major_) + "." + std::to_string(minor_) + ", " + str(GL_RENDERER) + ", " + str(GL_VERSION);
}

}  // namespace imp::drivers::egl
