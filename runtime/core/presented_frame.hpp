#pragma once
// A frame as it was shown on the display, in memory: what the session video records and
// what the console's live view shows (DESIGN: "Compositor -> async read-back ->
// latest-value slot / encoder thread per stream"). The frame loop hands one to its
// consumers after each present(); on a display with its own GPU surface (egl-window,
// egl-kms) the pixels come from the compositor's asynchronous read-back of a frame one or
// two frames earlier, so `sequence` and `index` say which frame it was.
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/image.hpp"

namespace imp {

struct PresentedFrame {
  // Both eyes, row 0 at the top; Rgba8 (the GL read-back) or Bgr8 (the CPU overlay).
  // Valid only during the call that hands them out: consumers copy what they keep.
  ImageView left, right;
  TimestampNs presentedNs = 0;  // CLOCK_MONOTONIC when the frame was handed to the display
  TimestampNs captureNs = 0;    // the camera frame's timestamp
  std::uint64_t sequence = 0;   // the camera frame's sequence
  std::uint64_t index = 0;      // frames the loop presented before this one
  double timeS = 0;             // camera clock since the run's first frame
  // Frames presented since the previous one handed out whose pixels never reached memory
  // (the GPU still busy with every read-back buffer): consumers count them as dropped.
  std::uint64_t lostBefore = 0;
};

}  // namespace imp
