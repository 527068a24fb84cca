#include "drivers/egl/egl_headless.hpp"

#include <vector>

#include "drivers/egl/egl_context.hpp"
#include "drivers/egl/egl_device_choice.hpp"
#include "runtime/core/log.hpp"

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

// What EGL_EXT_device_query reports of each device, for chooseEglDevice.
std::vector<egl::EglDeviceInfo> describeDevices(const EGLDeviceEXT* devices, EGLint count) {
  auto query = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  std::vector<egl::EglDeviceInfo> out(static_cast<std::size_t>(count));
  if (query == nullptr) return out;
  auto text = [&](EGLDeviceEXT d, EGLint name) {
    const char* s = query(d, name);
    return std::string(s != nullptr ? s : "");
  };
  for (std::size_t i = 0; i < out.size(); ++i) {
    egl::EglDeviceInfo& info = out[i];
    info.extensions = text(devices[i], EGL_EXTENSIONS);
    // Asked only where the extension says so: anything else is EGL_BAD_PARAMETER.
    if (egl::hasExtension(info.extensions.c_str(), "EGL_EXT_device_drm"))
      info.drmDevice = text(devices[i], EGL_DRM_DEVICE_FILE_EXT);
    if (egl::hasExtension(info.extensions.c_str(), "EGL_EXT_device_drm_render_node"))
      info.renderNode = text(devices[i], EGL_DRM_RENDER_NODE_FILE_EXT);  // NULL for Mesa's software device
  }
  return out;
}

Result<EGLDisplay> deviceDisplay(const std::string& wanted) {
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!egl::hasExtension(clientExtensions, "EGL_EXT_platform_device"))
    return fail(ErrorCode::Unsupported, "no EGL_EXT_platform_device");
  auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (queryDevices == nullptr) return fail(ErrorCode::Unsupported, "no eglQueryDevicesEXT");
  constexpr EGLint kMaxDevices = 16;
  EGLDeviceEXT devices[kMaxDevices];
  EGLint count = 0;
  if (!queryDevices(kMaxDevices, devices, &count)) return std::unexpected(egl::eglFailure("eglQueryDevicesEXT"));
  auto choice = egl::chooseEglDevice(describeDevices(devices, count), wanted);
  if (!choice) return std::unexpected(choice.error());
  log::get("egl")->info("headless EGL: {}", choice->why);
  return eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[choice->index], nullptr);
}

Result<EGLDisplay> platformDisplay(const std::string& platform, const std::string& device) {
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (platform == "surfaceless") {
    if (!egl::hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless"))
      return fail(ErrorCode::Unsupported, "no EGL_MESA_platform_surfaceless");
    return eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (platform == "device") return deviceDisplay(device);
  return eglGetDisplay(EGL_DEFAULT_DISPLAY);
}

Result<std::unique_ptr<GpuSurface>> open(const std::string& platform, const std::string& device) {
  auto display = platformDisplay(platform, device);
  if (!display) return fail(display.error().code, "EGL " + platform + ": " + display.error().message);
  auto context = std::make_unique<EglContext>();
  if (auto s = context->open(*display, EGL_PBUFFER_BIT); !s)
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

Result<std::unique_ptr<GpuSurface>> createHeadlessSurface(const std::string& platform, const std::string& device) {
  if (platform != "auto") {
    if (platform != "surfaceless" && platform != "device" && platform != "default")
      return fail(ErrorCode::InvalidArgument,
                  "unknown EGL platform '" + platform + "' (expected auto, surfaceless, device or default)");
    if (!device.empty() && platform != "device")
      return fail(ErrorCode::InvalidArgument, "an EGL device (" + device + ") is chosen on the device platform, not '" +
                                                  platform + "'");
    return open(platform, device);
  }
  // Only the device platform can be pointed at a node; surfaceless picks its own.
  if (!device.empty()) return open("device", device);
  std::string tried;
  for (const char* p : {"surfaceless", "device", "default"}) {
    auto surface = open(p, device);
    if (surface) return surface;
    tried += (tried.empty() ? "" : "; ") + surface.error().message;
  }
  return fail(ErrorCode::Disconnected, "no headless OpenGL ES 3 context: " + tried);
}

}  // namespace imp::drivers
