#pragma once
// The haptic loop's time on a device whose time is a stepped clock (hal/stepped_clock.hpp:
// the simulated arm in fast pace): lockstep time (lockstep_time.hpp) that follows the
// clock, so that the camera's advance to its next frame moves time one haptic tick at a
// time and every loop sees each of its ticks.
#include <memory>

#include "hal/stepped_clock.hpp"
#include "runtime/haptics/lockstep_time.hpp"

namespace imp::haptics {

class SteppedTime final : public TimeSource, public SteppedClock::Follower {
 public:
  // Follows `clock` from now until destroyed.
  explicit SteppedTime(std::shared_ptr<SteppedClock> clock);
  ~SteppedTime() override;
  SteppedTime(const SteppedTime&) = delete;
  SteppedTime& operator=(const SteppedTime&) = delete;

  std::unique_ptr<TickClock> clock(TimestampNs phaseNs) override { return time_.clock(phaseNs); }
  bool simulated() const override { return true; }
  void shutdown() override { time_.shutdown(); }

  void advance(SteppedClock& clock, double toS) override;

 private:
  std::shared_ptr<SteppedClock> clock_;
  LockstepTime time_;
};

}  // namespace imp::haptics
