#pragma once
// The glove's fingertip micro-switch: debounced, timestamped press/release edges.
#include <cstdint>
#include <optional>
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
  // Raw edges the debounce rule made no event of (hal/switch_debouncer.hpp), for a backend
  // that sees raw edges; nullopt for one that does not. Read from the polling thread.
  virtual std::optional<std::uint64_t> ignoredEdges() const { return std::nullopt; }
};

}  // namespace imp
