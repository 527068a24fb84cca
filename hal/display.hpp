#pragma once
// Where the composited stereo frame goes: the HMD, a window, PNG files, nowhere.
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/device.hpp"
#include "hal/image.hpp"

namespace imp {

struct CompositedFrame {
  ImageView left;
  ImageView right;
  TimestampNs captureTimestamp = 0;  // of the camera frame it was made from
  std::uint64_t sequence = 0;
};

class Display : public Device {
 public:
  virtual Status present(const CompositedFrame& frame) = 0;  // needs running
};

}  // namespace imp
