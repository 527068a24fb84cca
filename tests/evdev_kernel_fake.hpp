#pragma once
// The Griffin PowerMate as the kernel and libevdev hand it to the evdev driver, for its
// tests. Each behaviour is the source's:
// - powermate.c powermate_irq: every interrupt URB reports input_report_key(BTN_0,
//   data[0] & 0x01), input_report_rel(REL_DIAL, (signed char)data[1]), input_sync();
// - input.c input_get_disposition: a key is passed on only when its level changes, a
//   relative axis only when non-zero, and a SYN_REPORT only after a frame that has events
//   (input_handle_event flushes num_vals >= 2);
// - evdev.c: each client has a ring of events (evdev_compute_buffer_size: at least
//   EVDEV_MIN_BUFFER_SIZE, 64); when it is full, __pass_event discards every unread event
//   and queues SYN_DROPPED before the new one;
// - libevdev_next_event (libevdev.h, "SYN_DROPPED handling"): the SYN_DROPPED comes back
//   as LIBEVDEV_READ_STATUS_SYNC; libevdev then discards what is still in the kernel's
//   buffer, and in LIBEVDEV_READ_FLAG_SYNC mode returns the keys whose state differs from
//   what it last passed on, then a SYN_REPORT, then -EAGAIN; relative axes have no state
//   and are not synced; sync events not read in sync mode are discarded.
#include <deque>
#include <linux/input-event-codes.h>

#include "drivers/evdev/evdev_source.hpp"

namespace imp::testing {

class PowerMateEvdev final : public drivers::EvdevSource {
 public:
  static constexpr std::size_t kBufferSize = 64;  // evdev.c EVDEV_MIN_BUFFER_SIZE

  // One interrupt URB at `t`: the button bit and the signed dial byte.
  void urb(TimestampNs t, std::uint8_t buttons, std::uint8_t dial) {
    std::vector<drivers::InputEvent> frame;
    const bool down = (buttons & 0x01) != 0;
    if (down != kernelButton_) frame.push_back({t, EV_KEY, BTN_0, down ? 1 : 0}), kernelButton_ = down;
    if (const auto d = static_cast<std::int8_t>(dial); d != 0) frame.push_back({t, EV_REL, REL_DIAL, d});
    if (frame.empty()) return;
    frame.push_back({t, EV_SYN, SYN_REPORT, 0});
    for (const auto& e : frame) pass(e);
  }
  void unplug() { unplugged_ = true; }
  int opened = 0;

  Result<drivers::EvdevRead> next(drivers::EvdevMode mode, drivers::InputEvent& out) override {
    using drivers::EvdevRead;
    if (unplugged_) return fail(ErrorCode::Disconnected, "fake evdev: read failed (No such device)");
    if (mode == drivers::EvdevMode::Sync) {
      if (sync_.empty()) return EvdevRead::Again;
      out = sync_.front();
      sync_.pop_front();
      return EvdevRead::Sync;
    }
    sync_.clear();
    if (buffer_.empty()) return EvdevRead::Again;
    out = buffer_.front();
    buffer_.pop_front();
    if (out.type == EV_SYN && out.code == SYN_DROPPED) {
      buffer_.clear();  // libevdev drains the kernel's buffer before it syncs
      if (libevdevButton_ != kernelButton_) {
        sync_.push_back({out.timestamp, EV_KEY, BTN_0, kernelButton_ ? 1 : 0});
        libevdevButton_ = kernelButton_;
      }
      sync_.push_back({out.timestamp, EV_SYN, SYN_REPORT, 0});
      return EvdevRead::Sync;
    }
    if (out.type == EV_KEY && out.code == BTN_0) libevdevButton_ = out.value != 0;
    return EvdevRead::Success;
  }
  std::string describe() const override { return "fake PowerMate"; }

 private:
  void pass(const drivers::InputEvent& e) {
    if (buffer_.size() == kBufferSize) {
      buffer_.clear();
      buffer_.push_back({e.timestamp, EV_SYN, SYN_DROPPED, 0});
    }
    buffer_.push_back(e);
  }

  std::deque<drivers::InputEvent> buffer_;  // the evdev client's ring
  std::deque<drivers::InputEvent> sync_;    // libevdev's sync events after a SYN_DROPPED
  bool kernelButton_ = false, libevdevButton_ = false;
  bool unplugged_ = false;
};

}  // namespace imp::testing
