#pragma once
// Simulated time shared by the sim devices of one rig. In "fast" mode time moves
// only when the sim camera (or a test) advances it, frame by frame, so a run is
// deterministic and as fast as the machine; in "realtime" mode it follows
// CLOCK_MONOTONIC from start. Either way every timestamp a sim device emits is
// CLOCK_MONOTONIC nanoseconds: base + simulated seconds.
//
// In fast mode it is the rig's stepped clock (hal/stepped_clock.hpp): a follower (the
// haptic servo and physics loops, which must see every millisecond, not camera-frame
// jumps) takes over advanceTo(), moves time in its own steps with moveTo() and returns once
// its threads have caught up, so a fast run with a haptic loop stays deterministic.
#include <atomic>
#include <mutex>

#include "hal/clock.hpp"
#include "hal/stepped_clock.hpp"

namespace imp::sim {

class SimClock final : public SteppedClock {
 public:
  explicit SimClock(bool realtime = false) : realtime_(realtime) {}

  bool realtime() const { return realtime_; }

  // The first call fixes the monotonic base (sim time 0); later calls keep it.
  void start() {
    std::lock_guard lock(mutex_);
    if (!started_) {
      baseNs_ = monotonicNowNs();
      started_ = true;
    }
  }

  // Simulated seconds since start.
  double now() const override {
    if (realtime_ && started_) return nsToSeconds(monotonicNowNs() - baseNs_);
    return nowS_.load();
  }

  void setFollower(Follower* follower) override { follower_.store(follower); }

  // In realtime mode the follower is never called: time is the monotonic clock's.
  void advanceTo(double simS) override {
    if (Follower* f = follower_.load(); f != nullptr && !realtime_) return f->advance(*this, simS);
    moveTo(simS);
  }
  void moveTo(double simS) override {
    double current = nowS_.load();
    while (simS > current && !nowS_.compare_exchange_weak(current, simS)) {
    }
  }

  TimestampNs toMonotonic(double simS) const { return baseNs_ + secondsToNs(simS); }
  TimestampNs baseNs() const { return baseNs_; }

 private:
  bool realtime_;
  std::mutex mutex_;
  bool started_ = false;
  TimestampNs baseNs_ = 0;
  std::atomic<double> nowS_{0.0};
  std::atomic<Follower*> follower_{nullptr};
};

}  // namespace imp::sim
