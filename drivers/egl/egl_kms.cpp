#include "drivers/egl/egl_kms.hpp"

#include "drivers/egl/display_params.hpp"
#include "drivers/egl/kms_device.hpp"
#include "drivers/egl/kms_modifiers.hpp"
#include "drivers/egl/kms_scanout.hpp"
#include "drivers/egl/kms_select.hpp"
#include "drivers/egl/surface_display.hpp"

namespace imp::drivers::egl {
namespace {

struct KmsParams {
  std::string device = "auto";  // simpledrm may own card0: see kms_device.hpp
  std::string connector = "auto";
  std::string mode = "preferred";
  bool vsync = true;
};

class KmsDisplay final : public SurfaceDisplay {
 public:
  KmsDisplay(std::string name, KmsParams params, std::unique_ptr<KmsIo> io)
      : SurfaceDisplay(std::move(name)), params_(std::move(params)), io_(std::move(io)) {}
  ~KmsDisplay() override {
    if (scanout_) scanout_->stop();
    detach();     // the EGL surface and display go before the GBM surface and device
    io_.reset();  // which go before the DRM file descriptor
  }

  Status open(const ParamNode& p);

  Status stop() override {
    if (auto s = life_.toStopped(); !s) return s;
    scanout_->stop();
    return {};
  }
  std::string describe() const override {
    return "DRM/KMS " + connector_.name + " " + modeName(target_.mode) + " on " + devicePath_ + " (crtc " +
           std::to_string(target_.crtcId) + (params_.vsync ? ", vsync" : "") +
           (scanout_ && scanout_->framebufferModifiers() ? ", modifiers)" : ")");
  }

 protected:
  SurfaceSize drawableSize() const override { return {target_.mode.width, target_.mode.height}; }
  Status swap() override {
    if (auto s = scanout_->finishPendingFlip(); !s) return withContext(s.error(), prefix() + outputName() + ": ");
    if (auto s = SurfaceDisplay::swap(); !s) return s;
    if (auto s = scanout_->showFrontBuffer(); !s) return withContext(s.error(), prefix() + outputName() + ": ");
    return {};
  }
  std::string outputName() const override { return "KMS " + connector_.name + " on " + devicePath_; }

 private:
  Status openGl();

  KmsParams params_;
  std::unique_ptr<KmsIo> io_;
  std::string devicePath_;  // params_.device, or the card "auto" found
  KmsConnector connector_;
  KmsTarget target_;
  std::unique_ptr<KmsScanout> scanout_;
};

Status KmsDisplay::open(const ParamNode& p) {
  auto opened = openKmsDevice(*io_, params_.device, params_.connector);
  if (!opened) return keyError(p, "device", opened.error().message, opened.error().code);
  devicePath_ = opened->path;
  const KmsResources* resources = &opened->resources;
  auto connector = selectConnector(*resources, params_.connector, devicePath_, p);
  if (!connector) return std::unexpected(connector.error());
  connector_ = std::move(*connector);
  auto mode = selectMode(connector_, params_.mode, p);
  if (!mode) return std::unexpected(mode.error());
  auto crtc = selectCrtc(*resources, connector_);
  if (!crtc) return keyError(p, "connector", crtc.error().message, crtc.error().code);
  if (auto s = io_->saveCrtc(*crtc); !s) return withContext(s.error(), prefix());
  auto modifiers = createScanoutSurface(*io_, planSurface(*resources, *crtc), mode->width, mode->height, devicePath_);
  if (!modifiers) return withContext(modifiers.error(), prefix());
  target_ = KmsTarget{*crtc, connector_.id, *mode, *modifiers};
  scanout_ = std::make_unique<KmsScanout>(*io_, target_, params_.vsync);
  return openGl();
}

Status KmsDisplay::openGl() {
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(clientExtensions, "EGL_KHR_platform_gbm") && !hasExtension(clientExtensions, "EGL_MESA_platform_gbm"))
    return fail(ErrorCode::Unsupported, prefix() + "EGL has no GBM platform (EGL_KHR_platform_gbm)");
  auto context = std::make_unique<EglContext>();
  // Scanout needs the surface's format exactly: the config whose native visual is XRGB8888.
  if (auto s = context->open(eglGetPlatformDisplay(EGL_PLATFORM_GBM_KHR, io_->gbmDevice(), nullptr), EGL_WINDOW_BIT,
                             static_cast<EGLint>(kScanoutFormat));
      !s)
    return fail(s.error().code, prefix() + "EGL on " + devicePath_ + ": " + s.error().message);
  EGLSurface surface = eglCreatePlatformWindowSurface(context->display(), context->config(), io_->gbmSurface(), nullptr);
  if (surface == EGL_NO_SURFACE) return std::unexpected(eglFailure(prefix() + "eglCreatePlatformWindowSurface (GBM)"));
  // The swap interval means nothing to GBM; vsync is the page flip's to honour.
  return attach(std::move(context), surface, params_.vsync);
}

Result<KmsParams> parseKmsParams(const ParamNode& p) {
  if (auto s = p.checkKeys({"backend", "required", "device", "connector", "mode", "vsync"}); !s)
    return std::unexpected(s.error());
  KmsParams params;
  auto device = p.getOr<std::string>("device", params.device);
  if (!device) return std::unexpected(device.error());
  auto connector = p.getOr<std::string>("connector", params.connector);
  if (!connector) return std::unexpected(connector.error());
  auto mode = p.getOr<std::string>("mode", params.mode);
  if (!mode) return std::unexpected(mode.error());
  auto vsync = p.getOr<bool>("vsync", params.vsync);
  if (!vsync) return std::unexpected(vsync.error());
  if (device->empty()) return keyError(p, "device", "must be 'auto' or a DRM device such as /dev/dri/card1");
  if (connector->empty()) return keyError(p, "connector", "must be 'auto' or a connector name such as HDMI-A-1");
  return KmsParams{*device, *connector, *mode, *vsync};
}

}  // namespace

Result<std::unique_ptr<Display>> createKmsDisplay(const DeviceRequest& request, std::unique_ptr<KmsIo> io) {
  auto params = parseKmsParams(request.params);
  if (!params) return std::unexpected(params.error());
  if (!io) return fail(ErrorCode::Unsupported, "egl-kms: this build has no DRM/KMS support (libdrm and libgbm were missing)");
  auto display = std::make_unique<KmsDisplay>(request.name, std::move(*params), std::move(io));
  if (auto s = display->open(request.params); !s) return std::unexpected(s.error());
  return std::unique_ptr<Display>(std::move(display));
}

}  // namespace imp::drivers::egl
