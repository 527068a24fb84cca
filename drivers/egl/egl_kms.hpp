#pragma once
// Display backend "egl-kms": the compositor's OpenGL ES 3 output straight to the HMD
// through DRM/KMS + GBM, no display server - the station's production output. Every
// libdrm/libgbm call goes through KmsIo.
#include <functional>
#include <memory>

#include "drivers/egl/kms_io.hpp"
#include "hal/registry.hpp"

namespace imp::drivers::egl {

// Params: device ("auto", the default: the first DRM card with the output connected;
// or a path such as /dev/dri/card1), connector ("auto" or a name such as
// "HDMI-A-1"), mode ("preferred", "800x600", "800x600@60"), vsync. Opens the device,
// picks the output and makes the surface here; the first present() sets the mode.
Result<std::unique_ptr<Display>> createKmsDisplay(const DeviceRequest& request, std::unique_ptr<KmsIo> io);

}  // namespace imp::drivers::egl
