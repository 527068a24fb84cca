#include "drivers/egl/egl_headless.hpp"

#include <vector>

#include "drivers/egl/egl_context.hpp"

namespace imp::drivers {
namespace {

using egl::EglContext;

class HeadlessSurface final : public GpuSurface {
 public:
  HeadlessSurface(std::unique_ptr<EglContext> context, EGLSurface pbuffer, std::string platform)
      : context_(std::move(context)), pbuffer_(pbuffer), platform_(std::move(platform)) {}
  ~HeadlessSurface() override {
    if (pbuffer_ != EGL_NO_SURFACE) {
      context_->releaseCurrent();
      eglDestroySurface(context_->display(), pbuffer_);
    }
  }
  Status makeCurrent() override { return context_->makeCurrent(pbuffer_); }
  void releaseCurrent() override { context_->releaseCurrent(); }
  SurfaceSize size() const override { return {}; }
  Status swapBuffers() override { return {}; }
  std::string describe() const override { return context_->describe() + " (headless, " + platform_ + ")"; }

 private:
  std::unique_ptr<EglContext> context_;
  EGLSurface pbuffer_;
  std::string platform_;
};

EGLDisplay platformDisplay(const std::string& platform) {
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (platform == "surfaceless") {
    if (!egl::hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) return EGL_NO_DISPLAY;
    return eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (platform == "device") {
    if (!egl::hasExtension(clientExtensions, "EGL_EXT_platform_device")) return EGL_NO_DISPLAY;
    auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    if (queryDevices == nullptr) return EGL_NO_DISPLAY;
    EGLDeviceEXT devices[8];
    EGLint count = 0;
    if (!queryDevices(8, devices, &count) || count == 0) return EGL_NO_DISPLAY;
    return eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
  }
  return eglGetDisplay(EGL_DEFAULT_DISPLAY);
}

Result<std::unique_ptr<GpuSurface>> open(const std::string& platform) {
  auto context = std::make_unique<EglContext>();
  if (auto s = context->open(platformDisplay(platform), EGL_PBUFFER_BIT); !s)
    return fail(s.error().code, "EGL " + platform + ": " + s.error().message);
  EGLSurface pbuffer = EGL_NO_SURFACE;
  // Without surfaceless contexts a context needs some surface to be current on.
  if (!egl::hasExtension(eglQueryString(context->display(), EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
    const EGLint attributes[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
    pbuffer = eglCreatePbufferSurface(context->display(), context->config(), attributes);
    if (pbuffer == EGL_NO_SURFACE) return std::unexpected(egl::eglFailure("EGL " + platform + ": eglCreatePbufferSurface"));
  }
  auto surface = std::make_unique<HeadlessSurface>(std::move(context), pbuffer, platform);
  if (auto s = surface->makeCurrent(); !s) return fail(s.error().code, "EGL " + platform + ": " + s.error().message);
  return std::unique_ptr<GpuSurface>(std::move(surface));
}

}  // namespace

Result<std::unique_ptr<GpuSurface>> createHeadlessSurface(const std::string& platform) {
  if (platform != "auto") {
    if (platform != "surfaceless" && platform != "device" && platform != "default")
      return fail(ErrorCode::InvalidArgument,
                  "unknown EGL platform '" + platform + "' (expected auto, surfaceless, device or default)");
    return open(platform);
  }
  std::string tried;
  for (const char* p : {"surfaceless", "device", "default"}) {
    auto surface = open(p);
    if (surface) return surface;
    tried += (tried.empty() ? "" : "; ") + surface.error().message;
  }
  return fail(ErrorCode::Disconnected, "no headless OpenGL ES 3 context: " + tried);
}

}  // namespace imp::drivers
