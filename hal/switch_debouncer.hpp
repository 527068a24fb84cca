#pragma once
// The debounce rule every Switch backend applies to raw edges: an edge closer than
// the interval to the last accepted edge is bounce, and an edge that does not
// change the state is ignored; a level that differs from the accepted state once the
// interval has passed (a real press shorter than the bounce window) is accepted by
// settle(). Pure logic, so the sim, gpiod and hidapi backends
// agree and it is tested once.
#include <optional>

#include "hal/switch.hpp"

namespace imp {

class SwitchDebouncer {
 public:
  explicit SwitchDebouncer(TimestampNs intervalNs) : intervalNs_(intervalNs) {}

  // Returns the event to publish for a raw level change, or nothing for bounce.
  std::optional<SwitchEvent> onRawEdge(TimestampNs t, bool pressed) {
    raw_ = pressed;
    if (pressed == state_ || (accepted_ && t - lastAccepted_ < intervalNs_)) {
      ++ignored_;
      return std::nullopt;
    }
    state_ = pressed;
    accepted_ = true;
    lastAccepted_ = t;
    return SwitchEvent{t, pressed, ++sequence_};
  }

  // Call when time passes without edges: accepts a level that outlived the interval.
  std::optional<SwitchEvent> settle(TimestampNs now) {
    if (raw_ == state_ || now - lastAccepted_ < intervalNs_) return std::nullopt;
    state_ = raw_;
    lastAccepted_ += intervalNs_;
    return SwitchEvent{lastAccepted_, state_, ++sequence_};
  }

  bool pressed() const { return state_; }
  // Raw edges that made no event: bounce within the interval, or a level already held.
  std::uint64_t ignoredEdges() const { return ignored_; }

 private:
  TimestampNs intervalNs_;
  TimestampNs lastAccepted_ = 0;
  bool accepted_ = false;
  bool state_ = false;
  bool raw_ = false;
  std::uint64_t sequence_ = 0;
  std::uint64_t ignored_ = 0;
};

}  // namespace imp
