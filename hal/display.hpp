#pragma once
// Where the composited stereo frame goes: the HMD, a window, PNG files, nowhere.
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/device.hpp"
#include "hal/gpu_surface.hpp"
#include "hal/image.hpp"

namespace imp {

// Either two images (the compositor read its pixels back), or - for a display with its
// own GPU surface - nothing but the note that the frame is drawn there, ready to show.
struct CompositedFrame {
  ImageView left;
  ImageView right;
  bool drawnOnSurface = false;
  TimestampNs captureTimestamp = 0;  // of the camera frame it was made from
  std::uint64_t sequence = 0;
};

class Display : public Device {
 public:
  virtual Status present(const CompositedFrame& frame) = 0;  // needs running
  // Non-null for displays that show GL output directly (egl-window, egl-kms): the
  // compositor draws into it and present() swaps. Valid while the display lives.
  virtual GpuSurface* gpuSurface() { return nullptr; }
};

}  // namespace imp
