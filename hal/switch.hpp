#pragma once
// The glove's fingertip micro-switch: debounced, timestamped press/release edges.
#include <cstdint>
#include <vector>

#include "hal/clock.hpp"
#include "hal/device.hpp"

namespace imp {

struct SwitchEvent {
  TimestampNs timestamp = 0;  // CLOCK_MONOTONIC of the (first) edge
  bool pressed = false;
  std::uint64_t sequence = 0;  // per device, from 1, no gaps
};

struct SwitchInfo {
  TimestampNs debounceNs = 0;  // edges closer than this to the last accepted one are bounce
};

class Switch : public Device {
 public:
  virtual SwitchInfo info() const = 0;
  // Appends every event since the last poll to `out`; returns how many (needs running).
  virtual Result<std::size_t> poll(std::vector<SwitchEvent>& out) = 0;
  virtual bool pressed() const = 0;
};

}  // namespace imp
