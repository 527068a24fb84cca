#include "drivers/egl/egl_device_choice.hpp"

#include "drivers/egl/egl_context.hpp"

namespace imp::drivers::egl {
namespace {

bool isSoftware(const EglDeviceInfo& d) { return hasExtension(d.extensions.c_str(), "EGL_MESA_device_software"); }

std::string nodeOf(const EglDeviceInfo& d) {
  if (isSoftware(d)) return "software";
  return !d.renderNode.empty() ? d.renderNode : !d.drmDevice.empty() ? d.drmDevice : "no DRM node";
}

std::string deviceList(const std::vector<EglDeviceInfo>& devices) {
  std::string list;
  for (const EglDeviceInfo& d : devices) list += (list.empty() ? "" : ", ") + nodeOf(d);
  return list.empty() ? "none" : list;
}

}  // namespace

Result<EglDeviceChoice> chooseEglDevice(const std::vector<EglDeviceInfo>& devices, const std::string& wanted) {
  if (!wanted.empty()) {
    for (std::size_t i = 0; i < devices.size(); ++i)
      if (!isSoftware(devices[i]) && (devices[i].drmDevice == wanted || devices[i].renderNode == wanted))
        return EglDeviceChoice{i, "EGL device " + std::to_string(i) + " on " + wanted + ", as configured"};
    return fail(ErrorCode::NotFound, "no EGL device on " + wanted + " (devices: " + deviceList(devices) + ")");
  }
  // A render node is what a GPU renders through. Mesa lists DRM devices only with one
  // (egldevice.c _eglDeviceRefreshList skips the rest); a device naming only its card
  // comes from another vendor's EGL that does not report render nodes - still hardware.
  for (std::size_t i = 0; i < devices.size(); ++i)
    if (!isSoftware(devices[i]) && !devices[i].renderNode.empty())
      return EglDeviceChoice{i, "hardware EGL device " + std::to_string(i) + " on " + devices[i].renderNode};
  for (std::size_t i = 0; i < devices.size(); ++i)
    if (!isSoftware(devices[i]) && !devices[i].drmDevice.empty())
      return EglDeviceChoice{i, "hardware EGL device " + std::to_string(i) + " on " + devices[i].drmDevice +
                                    " (it names no render node)"};
  for (std::size_t i = 0; i < devices.size(); ++i)
    if (isSoftware(devices[i]))
      return EglDeviceChoice{i, "no hardware EGL device (devices: " + deviceList(devices) +
                                    "): Mesa's software device (EGL_MESA_device_software)"};
  if (!devices.empty())
    return EglDeviceChoice{0, "no EGL device names a DRM node or is software: device 0 (" + nodeOf(devices[0]) + ")"};
  return fail(ErrorCode::Disconnected, "eglQueryDevicesEXT lists no device");
}

}  // namespace imp::drivers::egl
