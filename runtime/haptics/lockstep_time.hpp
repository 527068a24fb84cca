#pragma once
// Simulated time in lockstep with the haptic loops, for the simulated rig in fast pace:
// whoever moves time on (the sim camera, frame by frame, through SimClock's follower;
// or a test) moves it only as far as the next tick some loop is due for, waits until
// that loop has ticked and is asleep again, and so on up to the time asked for. Every
// loop thus sees every one of its ticks at its exact time, one loop at a time, and what
// the frame loop reads after an advance does not depend on thread scheduling.
#include <array>
#include <condition_variable>
#include <functional>
#include <mutex>

#include "runtime/haptics/tick_clock.hpp"

namespace imp::haptics {

class LockstepTime final : public TimeSource {
 public:
  static constexpr int kMaxLoops = 4;
  explicit LockstepTime(TimestampNs startNs = 0) : now_(startNs) {}

  // Each clock attaches a loop when made and detaches it when destroyed.
  std::unique_ptr<TickClock> clock(TimestampNs phaseNs) override;
  bool simulated() const override { return true; }
  void shutdown() override;

  TimestampNs now() const;
  // Moves time to `toNs` in steps, as described above; `publish` is told each step's
  // time (to move the simulated devices' clock along) before the loops due then run.
  // Returns at once (publishing `toNs`) once shut down.
  void advanceTo(TimestampNs toNs, const std::function<void(TimestampNs)>& publish);

 private:
  friend class LockstepClock;
  int attach(TimestampNs phaseNs);
  void detach(int id);
  bool waitUntil(int id, TimestampNs due);
  bool idle() const;  // every attached loop is asleep until after now

  struct Loop {
    bool attached = false, waiting = false;
    TimestampNs due = 0, phase = 0;
  };
  mutable std::mutex mutex_;
  std::condition_variable loopsCv_, advancerCv_;
  std::array<Loop, kMaxLoops> loops_{};
  TimestampNs now_ = 0;
  bool shutdown_ = false;
};

}  // namespace imp::haptics
