#pragma once
// The one check of a camera's frame rate, for every reader of one (the sim camera's and
// the V4L2 camera's `fps`), and the words of a frame that did not come. The frame loop
// waits 1 s for a frame: below 1 fps every frame came too late and the run ended in "no
// frame within the timeout" that named no rate (issue 30: `fps: 0.2` passed its check).
#include <cstdio>
#include <string>
#include <string_view>

#include "hal/param_tree.hpp"

namespace imp {

inline constexpr double kMinCameraFps = 1, kMaxCameraFps = 240;

// node[key] (or `fallback` when absent) as a camera rate in [1, 240] fps.
inline Result<double> readCameraFps(const ParamNode& node, std::string_view key, double fallback) {
  auto fps = node.getOr<double>(key, fallback);
  if (!fps) return fps;
  if (*fps >= kMinCameraFps && *fps <= kMaxCameraFps) return fps;
  return node.find(key)->error("must be within [1, 240] fps (the frame loop waits 1 s for a frame)");
}

// "camera 'cam': no frame within the timeout of 1 s at 0.2 fps (a frame every 5 s)"
inline std::string noFrameWithin(std::string_view camera, double timeoutS, double fps) {
  char text[160];
  std::snprintf(text, sizeof text, ": no frame within the timeout of %g s at %g fps (a frame every %g s)", timeoutS, fps,
                fps > 0 ? 1 / fps : 0.0);
  return std::string(camera) + text;
}

}  // namespace imp
