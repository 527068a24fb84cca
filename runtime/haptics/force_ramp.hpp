#pragma once
// Forces ramp up from zero at the start and after every stall, so that a tool left far
// from the handle (the physics ran on, or the coupling was off) does not jerk the
// user's hand: the coupling force is scaled from 0 to 1 over the ramp time.
#include <algorithm>

#include "hal/clock.hpp"

namespace imp::haptics {

class ForceRamp {
 public:
  explicit ForceRamp(double rampS = 0.5) : rampNs_(secondsToNs(rampS)) {}

  // The next scale() starts from zero again.
  void restart() { running_ = false; }
  bool running() const { return running_; }

  // 0 at the first call after a restart, then rising linearly to 1 over the ramp time.
  double scale(TimestampNs now) {
    if (!running_) {
      running_ = true;
      startNs_ = now;
    }
    if (rampNs_ <= 0) return 1.0;
    return std::clamp(static_cast<double>(now - startNs_) / static_cast<double>(rampNs_), 0.0, 1.0);
  }

 private:
  TimestampNs rampNs_;
  TimestampNs startNs_ = 0;
  bool running_ = false;
};

}  // namespace imp::haptics
