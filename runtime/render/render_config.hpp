#pragma once
// A run config's `render` section: whether frames are composited with OpenGL ES (the
// default) or only annotated on the CPU, which headless EGL platform to use when the
// display has no GPU surface of its own, and the picture's settings.
#include <string>

#include "hal/param_tree.hpp"
#include "runtime/render/compositor.hpp"

namespace imp::render {

struct RenderConfig {
  bool enabled = true;
  std::string headlessPlatform = "auto";  // drivers/egl: auto, surfaceless, device, default
  std::string headlessDevice;             // "" or a /dev/dri node the EGL device must have
  bool debugOverlay = false;              // draw detected tags, fingertips and state onto the camera image
  CompositorSettings compositor;
  // A relative `model.file` is found next to the file that names it.
  static Result<RenderConfig> parse(const ParamNode& render);
};

}  // namespace imp::render
