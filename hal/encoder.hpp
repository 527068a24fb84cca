#pragma once
// The tangible knob's rotary encoder.
#include <cstdint>
#include <vector>

#include "hal/clock.hpp"
#include "hal/device.hpp"

namespace imp {

struct EncoderEvent {
  TimestampNs timestamp = 0;
  std::int32_t delta = 0;   // counts since the previous event (signed: + is clockwise)
  std::int64_t count = 0;   // absolute count since start
  double angleRad = 0;      // count converted with countsPerRevolution, not wrapped
  std::uint64_t sequence = 0;
};

struct EncoderInfo {
  int countsPerRevolution = 0;
};

class Encoder : public Device {
 public:
  virtual EncoderInfo info() const = 0;
  virtual Result<std::size_t> poll(std::vector<EncoderEvent>& out) = 0;
  virtual std::int64_t count() const = 0;
};

}  // namespace imp
