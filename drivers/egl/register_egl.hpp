#pragma once
// The egl driver's displays: "egl-window" (an X11 window) and "egl-kms" (the HMD
// output through DRM/KMS + GBM). A backend whose library was missing at build time
// is still registered, and says so when a rig asks for it.
#include <functional>
#include <memory>

#include "drivers/egl/kms_io.hpp"
#include "hal/registry.hpp"

namespace imp::drivers {

// `kmsIo` is the seam to libdrm/libgbm (the real calls by default; a fake in tests).
void registerEglDisplays(DeviceRegistry& registry,
                         std::function<std::unique_ptr<egl::KmsIo>()> kmsIo = egl::systemKmsIo);

}  // namespace imp::drivers
