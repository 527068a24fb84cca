#pragma once
// The count every Encoder backend keeps: signed steps summed into the absolute count,
// the angle from the counts per revolution, events numbered from 1 without gaps.
// Pure logic, so the sim, gpiod and hidapi backends agree (as SwitchDebouncer does for
// switches).
#include <cmath>
#include <numbers>

#include "hal/encoder.hpp"

namespace imp {

class EncoderCounter {
 public:
  explicit EncoderCounter(int countsPerRevolution) : countsPerRevolution_(countsPerRevolution) {}

  // The event for `delta` counts at `t` (delta != 0).
  EncoderEvent step(TimestampNs t, std::int32_t delta) {
    count_ += delta;
    const double angle = 2 * std::numbers::pi * static_cast<double>(count_) / countsPerRevolution_;
    return EncoderEvent{t, delta, count_, angle, ++sequence_};
  }
  std::int64_t count() const { return count_; }
  int countsPerRevolution() const { return countsPerRevolution_; }

 private:
  int countsPerRevolution_;
  std::int64_t count_ = 0;
  std::uint64_t sequence_ = 0;
};

}  // namespace imp
