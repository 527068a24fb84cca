#pragma once
// Which EGL device the headless "device" platform renders on. eglQueryDevicesEXT
// lists Mesa's software device first (egldevice.c: _eglGlobal.DeviceList starts at
// _eglSoftwareDevice, "the first device is always software"), so devices[0] is
// llvmpipe even on a PC with a GPU. The choice goes by DRM node instead
// (EGL_EXT_device_drm, EGL_EXT_device_drm_render_node), and takes the software
// device only when there is no hardware one. Pure, over what EGL reported.
#include <cstddef>
#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::drivers::egl {

struct EglDeviceInfo {
  std::string extensions;  // eglQueryDeviceStringEXT(EGL_EXTENSIONS)
  std::string drmDevice;   // EGL_DRM_DEVICE_FILE_EXT: /dev/dri/cardN, "" if none
  std::string renderNode;  // EGL_DRM_RENDER_NODE_FILE_EXT: /dev/dri/renderDN, "" if none
};

struct EglDeviceChoice {
  std::size_t index = 0;
  std::string why;  // for the log: which device and why this one
};

// `wanted`: "" (choose) or a /dev/dri node, card or render node, that the device
// must have; a node no device has is an error, never the software device.
Result<EglDeviceChoice> chooseEglDevice(const std::vector<EglDeviceInfo>& devices, const std::string& wanted);

}  // namespace imp::drivers::egl
