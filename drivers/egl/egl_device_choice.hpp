#pragma once
// Which EGL device the headless "device" platform renders on. Mesa keeps its
// software device first in its device list (egldevice.c: "the first device is always
// software"); Mesa releases that hand the list out in that order make devices[0]
// llvmpipe even on a PC with a GPU, later ones put it last. Either way the choice goes
// by DRM node (EGL_EXT_device_drm, EGL_EXT_device_drm_render_node), not by index, and
// takes the software device (EGL_MESA_device_software) only when there is no hardware
// one. Pure, over what EGL reported.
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
