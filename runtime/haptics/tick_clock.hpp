#pragma once
// The time the haptic loops tick on. On a real device (and the simulated one at real
// time) that is CLOCK_MONOTONIC, slept on with clock_nanosleep(TIMER_ABSTIME) so that
// periods do not drift. On the simulated rig in fast pace it is the simulation's time,
// in lockstep (lockstep_time.hpp), so that a run is deterministic.
#include <memory>

#include "hal/clock.hpp"

namespace imp::haptics {

// One loop's clock (each loop has its own: lockstep time waits for every loop).
class TickClock {
 public:
  virtual ~TickClock() = default;
  virtual TimestampNs now() const = 0;
  // Until `due` on this clock; false when the time was shut down (the loop ends).
  virtual bool sleepUntil(TimestampNs due) = 0;
};

class TimeSource {
 public:
  virtual ~TimeSource() = default;
  // A clock for one loop. `phaseNs` offsets its ticks in simulated time, so that no two
  // loops are due at the same instant (the order of their ticks is then fixed).
  virtual std::unique_ptr<TickClock> clock(TimestampNs phaseNs) = 0;
  // Simulated: periods are exact by construction and a stall stops time, so there is
  // no period to measure and no watchdog to run.
  virtual bool simulated() const = 0;
  // Ends every sleep (the loops are stopping).
  virtual void shutdown() {}
};

class MonotonicTickClock final : public TickClock {
 public:
  TimestampNs now() const override { return monotonicNowNs(); }
  bool sleepUntil(TimestampNs due) override;
};

class MonotonicTime final : public TimeSource {
 public:
  std::unique_ptr<TickClock> clock(TimestampNs) override { return std::make_unique<MonotonicTickClock>(); }
  bool simulated() const override { return false; }
};

}  // namespace imp::haptics
