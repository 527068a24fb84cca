#pragma once
// A GL context with no window: Mesa's surfaceless platform (llvmpipe here and in CI),
// EGL devices (a GPU without a display server), else the default display with a
// pbuffer. The compositor draws into framebuffer objects and reads them back.
#include <memory>
#include <string>

#include "hal/gpu_surface.hpp"

namespace imp::drivers {

// `platform`: "auto" (try in the order above), "surfaceless", "device" or "default".
// `device`: "" or a /dev/dri node (card or render node) the EGL device must have; it
// implies the device platform. Without it the device platform takes the first
// hardware device by DRM node, and Mesa's software device only when there is none
// (egl_device_choice.hpp).
Result<std::unique_ptr<GpuSurface>> createHeadlessSurface(const std::string& platform = "auto",
                                                          const std::string& device = "");

}  // namespace imp::drivers
