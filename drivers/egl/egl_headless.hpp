#pragma once
// A GL context with no window: Mesa's surfaceless platform (llvmpipe here and in CI),
// EGL devices (a GPU without a display server), else the default display with a
// pbuffer. The compositor draws into framebuffer objects and reads them back.
#include <memory>
#include <string>

#include "hal/gpu_surface.hpp"

namespace imp::drivers {

// `platform`: "auto" (try in the order above), "surfaceless", "device" or "default".
Result<std::unique_ptr<GpuSurface>> createHeadlessSurface(const std::string& platform = "auto");

}  // namespace imp::drivers
