#pragma once
// Every libdrm and libgbm call the egl-kms display makes, behind a seam: the real
// ones in kms_io.cpp (the only code that includes xf86drm.h and gbm.h), a fake in
// tests - so device, connector and mode selection, the modifier path and its
// fallback, and the lock/flip/release sequence are tested without a GPU. Plain
// structs here, no vendor types.
#include <array>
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

// A plane as drmModeGetPlane and its properties report it.
struct KmsPlane {
  std::uint32_t id = 0;
  std::uint32_t possibleCrtcs = 0;  // bit i: crtcs[i] of KmsResources
  bool primary = false;             // property "type" == DRM_PLANE_TYPE_PRIMARY
  // The IN_FORMATS property's blob, raw (struct drm_format_modifier_blob, drm_mode.h);
  // empty when the plane has no IN_FORMATS (drivers without modifier support).
  std::vector<std::uint8_t> inFormats;
};

struct KmsResources {
  std::vector<KmsConnector> connectors;
  std::vector<KmsEncoder> encoders;
  std::vector<std::uint32_t> crtcs;
  std::vector<KmsPlane> planes;  // with DRM_CLIENT_CAP_UNIVERSAL_PLANES, so primaries are listed
  bool addFb2Modifiers = false;  // drmGetCap(DRM_CAP_ADDFB2_MODIFIERS)
  std::string driver;            // drmGetVersion's name: "simpledrm", "amdgpu", "i915" ...
};

// One entry of drmGetDevices2; empty strings for the nodes a device lacks.
struct KmsDeviceNode {
  std::string primary;  // /dev/dri/cardN: modesetting needs this one
  std::string render;   // /dev/dri/renderDN
};

// DRM_FORMAT_MOD_INVALID (drm_fourcc.h): a buffer whose layout is implicit - no
// modifier to hand to drmModeAddFB2WithModifiers.
constexpr std::uint64_t kModifierInvalid = 0x00ffffffffffffffULL;
constexpr std::uint64_t kModifierLinear = 0;

// What drmModeAddFB2(WithModifiers) needs of a GBM buffer (gbm_bo_get_*_for_plane).
struct KmsBufferLayout {
  std::uint32_t width = 0, height = 0, format = 0;
  int planes = 1;
  std::array<std::uint32_t, 4> handles{}, strides{}, offsets{};
  std::uint64_t modifier = kModifierInvalid;  // gbm_bo_get_modifier
};

// A gbm_bo* to everything outside kms_io.cpp.
using KmsBuffer = void*;

// GBM_FORMAT_XRGB8888 (fourcc 'XR24'): what the surface is made with and what the EGL
// config's native visual must be. kms_io.cpp checks it against gbm.h.
constexpr std::uint32_t kScanoutFormat = 0x34325258;

class KmsIo {
 public:
  virtual ~KmsIo() = default;

  // drmGetDevices2: every DRM device, in the kernel's order.
  virtual Result<std::vector<KmsDeviceNode>> devices() = 0;
  // Opens the DRM device (closing one opened before); Disconnected (naming the path)
  // when it is not there.
  virtual Status open(const std::string& devicePath) = 0;
  virtual Result<KmsResources> resources() = 0;
  // gbm_create_device (once) + a GBM surface of XRGB8888 for SCANOUT | RENDERING:
  // gbm_surface_create_with_modifiers when `modifiers` is not empty, else
  // gbm_surface_create. A failed call leaves no surface and may be retried.
  virtual Status createSurface(int width, int height, const std::vector<std::uint64_t>& modifiers) = 0;
  virtual void* gbmDevice() = 0;   // for eglGetPlatformDisplay(EGL_PLATFORM_GBM_KHR)
  virtual void* gbmSurface() = 0;  // for eglCreatePlatformWindowSurface

  // gbm_surface_lock_front_buffer after eglSwapBuffers; nullptr when it fails.
  virtual KmsBuffer lockFrontBuffer() = 0;
  virtual void releaseBuffer(KmsBuffer buffer) = 0;
  // The framebuffer cached on a buffer (gbm_bo_get_user_data), 0 if none yet.
  virtual std::uint32_t cachedFramebuffer(KmsBuffer buffer) = 0;
  // gbm_bo_set_user_data: the framebuffer is removed when GBM destroys the buffer.
  virtual void cacheFramebuffer(KmsBuffer buffer, std::uint32_t framebuffer) = 0;
  virtual KmsBufferLayout bufferLayout(KmsBuffer buffer) = 0;
  // drmModeAddFB2WithModifiers(DRM_MODE_FB_MODIFIERS) with every plane of `layout`
  // when `withModifiers`, else drmModeAddFB2 with plane 0 only.
  virtual Result<std::uint32_t> addFramebuffer(const KmsBufferLayout& layout, bool withModifiers) = 0;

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
