#pragma once
// Display backend "egl-window": the compositor's OpenGL ES 3 output in an X11 window
// (Xlib + EGL_PLATFORM_X11_KHR) - the desk setup, and the HMD as a second X screen.
// Closing the window makes present() fail with Disconnected; resizes are followed.
#include <memory>

#include "hal/registry.hpp"

namespace imp::drivers::egl {

// Params: width, height, fullscreen, title, vsync, x11_display (default $DISPLAY).
// Opens the X display and the window here, so `imp devices` tells whether it works.
Result<std::unique_ptr<Display>> createWindowDisplay(const DeviceRequest& request);

}  // namespace imp::drivers::egl
