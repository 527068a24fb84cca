#pragma once
// Which output the egl-kms display drives: a connector ("auto" = the first connected
// one, or a name such as "HDMI-A-1"), one of its modes ("preferred", "800x600",
// "800x600@60") and a CRTC that can drive it. Pure functions over what KmsIo reported;
// errors name the config key and the device.
#include <string>

#include "drivers/egl/kms_io.hpp"
#include "hal/param_tree.hpp"

namespace imp::drivers::egl {

// `device` is the display's config node: errors name its `connector` / `mode` key.
Result<KmsConnector> selectConnector(const KmsResources& resources, const std::string& wanted,
                                     const std::string& devicePath, const ParamNode& device);
Result<KmsMode> selectMode(const KmsConnector& connector, const std::string& wanted, const ParamNode& device);
Result<std::uint32_t> selectCrtc(const KmsResources& resources, const KmsConnector& connector);

// "1920x1080@60"
std::string modeName(const KmsMode& mode);

}  // namespace imp::drivers::egl
