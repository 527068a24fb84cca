#pragma once
// The watchdog (its own thread, above the servo's priority): a servo tick or physics
// step still running `stall` after it began, or a loop whose next tick is `stall` late,
// is a stall. It then commands zero force itself - the stalled servo cannot - and
// holds the servo at zero until both loops tick again; the servo then ramps up. It
// wakes at the next instant a stall could be seen, so a stall is caught within its
// threshold plus a wake-up. Only on real time: in lockstep a stall stops time itself.
#include <array>
#include <atomic>
#include <cstdint>

#include "hal/haptic_device.hpp"
#include "runtime/haptics/loop_channels.hpp"

namespace imp::haptics {

struct StallRule {
  TimestampNs periodNs = 1'000'000;
  TimestampNs stallNs = 500'000;
};

// A loop's heartbeat as read at one instant.
struct BeatView {
  bool begun = false;    // it has ticked at least once
  bool running = false;  // a tick is in progress
  TimestampNs lastBegin = 0;
};
BeatView view(const Heartbeat& beat);

// Whether the loop is stalled at `now`, and from when it would be if nothing changes.
bool stalledAt(const BeatView& beat, TimestampNs now, const StallRule& rule);
TimestampNs stallDeadline(const BeatView& beat, const StallRule& rule);

// A stall as the watchdog handled it (monotonic ns).
struct StallRecord {
  bool servo = false;            // else the physics
  TimestampNs onset = 0;         // when the stalled tick began, or the missed one was due
  TimestampNs forceZeroed = 0;   // when the zero force command returned
};

class Watchdog {
 public:
  static constexpr int kRecords = 64;
  Watchdog(HapticDevice& device, LoopChannels& channels, StallRule servo, StallRule physics)
      : device_(device), ch_(channels), servo_(servo), physics_(physics) {}

  // One look at `now`; returns when to look next. Public for tests with a made-up clock.
  TimestampNs check(TimestampNs now);
  void run(const std::atomic<bool>& stop);

  // The last kRecords stalls; read after the thread ended.
  int recordCount() const { return static_cast<int>(std::min<std::uint64_t>(count_, kRecords)); }
  const StallRecord& record(int i) const { return records_[static_cast<std::size_t>(i)]; }

 private:
  void trip(bool servo, TimestampNs onset, TimestampNs now);

  HapticDevice& device_;
  LoopChannels& ch_;
  StallRule servo_, physics_;
  std::array<StallRecord, kRecords> records_{};
  std::uint64_t count_ = 0;
};

}  // namespace imp::haptics
