#pragma once
// Every libdrm and libgbm call the egl-kms display makes, behind a seam: the real
// ones in kms_io.cpp (the only code that includes xf86drm.h and gbm.h), a fake in
// tests - so connector and mode selection and the lock/flip/release sequence are
// tested without a GPU. Plain structs here, no vendor types.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::drivers::egl {

struct KmsMode {
  int width = 0, height = 0;
  int refreshHz = 0;
  bool preferred = false;  // DRM_MODE_TYPE_PREFERRED: the panel's native mode
  int index = 0;           // in its connector's mode list, for the real implementation
};

struct KmsConnector {
  std::uint32_t id = 0;
  std::string name;  // "HDMI-A-1", as the kernel and xrandr spell it
  bool connected = false;
  std::uint32_t encoderId = 0;  // the one driving it now, 0 if none
  std::vector<std::uint32_t> encoders;
  std::vector<KmsMode> modes;
};

struct KmsEncoder {
  std::uint32_t id = 0;
  std::uint32_t crtcId = 0;         // driving it now, 0 if none
  std::uint32_t possibleCrtcs = 0;  // bit i: crtcs[i] of KmsResources
};

struct KmsResources {
  std::vector<KmsConnector> connectors;
  std::vector<KmsEncoder> encoders;
  std::vector<std::uint32_t> crtcs;
};

// A gbm_bo* to everything outside kms_io.cpp.
using KmsBuffer = void*;

// GBM_FORMAT_XRGB8888 (fourcc 'XR24'): what the surface is made with and what the EGL
// config's native visual must be. kms_io.cpp checks it against gbm.h.
constexpr std::uint32_t kScanoutFormat = 0x34325258;

class KmsIo {
 public:
  virtual ~KmsIo() = default;

  // Opens the DRM device; Disconnected (naming the path) when it is not there.
  virtual Status open(const std::string& devicePath) = 0;
  virtual Result<KmsResources> resources() = 0;
  // gbm_create_device + gbm_surface_create(XRGB8888, SCANOUT | RENDERING).
  virtual Status createSurface(int width, int height) = 0;
  virtual void* gbmDevice() = 0;   // for eglGetPlatformDisplay(EGL_PLATFORM_GBM_KHR)
  virtual void* gbmSurface() = 0;  // for eglCreatePlatformWindowSurface

  // gbm_surface_lock_front_buffer after eglSwapBuffers; nullptr when it fails.
  virtual KmsBuffer lockFrontBuffer() = 0;
  virtual void releaseBuffer(KmsBuffer buffer) = 0;
  // The framebuffer cached on a buffer (gbm_bo_get_user_data), 0 if none yet.
  virtual std::uint32_t cachedFramebuffer(KmsBuffer buffer) = 0;
  // gbm_bo_set_user_data: the framebuffer is removed when GBM destroys the buffer.
  virtual void cacheFramebuffer(KmsBuffer buffer, std::uint32_t framebuffer) = 0;
  virtual Result<std::uint32_t> addFramebuffer(KmsBuffer buffer) = 0;  // drmModeAddFB2

  // drmModeGetCrtc, kept to put back on restoreCrtc().
  virtual Status saveCrtc(std::uint32_t crtcId) = 0;
  virtual Status setCrtc(std::uint32_t crtcId, std::uint32_t framebuffer, std::uint32_t connectorId,
                         const KmsMode& mode) = 0;
  // drmModePageFlip with DRM_MODE_PAGE_FLIP_EVENT (and _ASYNC when `async`).
  virtual Status pageFlip(std::uint32_t crtcId, std::uint32_t framebuffer, bool async) = 0;
  // poll + drmHandleEvent until the flip event or `timeoutMs`: true if it came.
  virtual Result<bool> waitForFlip(int timeoutMs) = 0;
  virtual void restoreCrtc() = 0;
};

// The real libdrm/libgbm calls; nullptr when the driver was built without them.
std::unique_ptr<KmsIo> systemKmsIo();

}  // namespace imp::drivers::egl
