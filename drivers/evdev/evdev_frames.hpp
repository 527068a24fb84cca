#pragma once
// Input events grouped into the frames the kernel sends (events up to a SYN_REPORT
// happened at once and carry one timestamp), with SYN_DROPPED handled as libevdev
// documents it: when the kernel's client buffer overflowed (evdev.c __pass_event:
// everything unread is discarded and a SYN_DROPPED queued), the incomplete frame is
// discarded, and the events libevdev then returns with LIBEVDEV_READ_FLAG_SYNC (until
// -EAGAIN) are the device's state now. Keys are synced (a button released during the
// overflow is seen released); relative axes are not, so the dial's counts in the
// dropped events are gone - counted as a drop, not guessed. Pure logic.
#include <cstdint>
#include <optional>
#include <vector>

#include "drivers/evdev/evdev_source.hpp"

namespace imp::drivers {

struct EvdevFrame {
  TimestampNs timestamp = 0;        // the SYN_REPORT's
  std::vector<InputEvent> events;   // the frame's EV_KEY and EV_REL events
  bool resynced = false;            // the state after a SYN_DROPPED, not motion
};

// A key's level in the frame (1 press, 2 autorepeat: pressed; 0 released), if it is there.
std::optional<bool> keyLevel(const EvdevFrame& frame, std::uint16_t code);
// The sum of a relative axis' values in the frame (0 when it is not there).
std::int32_t relativeSum(const EvdevFrame& frame, std::uint16_t code);

class EvdevFrameReader {
 public:
  // Reads every waiting event; appends the complete frames.
  Status read(EvdevSource& source, std::vector<EvdevFrame>& out);
  std::uint64_t drops() const { return drops_; }  // SYN_DROPPED seen

 private:
  void apply(const InputEvent& event, std::vector<EvdevFrame>& out);
  void discardPartial() { partial_ = {}; }

  EvdevMode mode_ = EvdevMode::Normal;
  EvdevFrame partial_;
  std::uint64_t drops_ = 0;
};

}  // namespace imp::drivers
