#include "runtime/haptics/lockstep_time.hpp"

#include <algorithm>

namespace imp::haptics {

class LockstepClock final : public TickClock {
 public:
  LockstepClock(LockstepTime& time, int id) : time_(time), id_(id) {}
  ~LockstepClock() override { time_.detach(id_); }
  TimestampNs now() const override { return time_.now(); }
  bool sleepUntil(TimestampNs due) override { return time_.waitUntil(id_, due); }

 private:
  LockstepTime& time_;
  int id_;
};

std::unique_ptr<TickClock> LockstepTime::clock(TimestampNs phaseNs) {
  const int id = attach(phaseNs);
  if (id < 0) return nullptr;
  return std::make_unique<LockstepClock>(*this, id);
}

int LockstepTime::attach(TimestampNs phaseNs) {
  std::lock_guard lock(mutex_);
  for (int i = 0; i < kMaxLoops; ++i) {
    if (loops_[i].attached) continue;
    // Not waiting yet: an advance holds until the new loop is asleep for the first time.
    loops_[i] = Loop{true, false, now_, phaseNs};
    return i;
  }
  return -1;
}

void LockstepTime::detach(int id) {
  std::lock_guard lock(mutex_);
  loops_[id] = Loop{};
  advancerCv_.notify_all();
}

TimestampNs LockstepTime::now() const {
  std::lock_guard lock(mutex_);
  return now_;
}

void LockstepTime::shutdown() {
  std::lock_guard lock(mutex_);
  shutdown_ = true;
  loopsCv_.notify_all();
  advancerCv_.notify_all();
}

bool LockstepTime::idle() const {
  return std::all_of(loops_.begin(), loops_.end(),
                     [&](const Loop& l) { return !l.attached || (l.waiting && l.due > now_); });
}

bool LockstepTime::waitUntil(int id, TimestampNs due) {
  std::unique_lock lock(mutex_);
  Loop& loop = loops_[id];
  // A loop's ticks are offset by its phase: two loops are never due at the same time.
  loop.due = due + loop.phase;
  loop.waiting = true;
  advancerCv_.notify_all();
  loopsCv_.wait(lock, [&] { return shutdown_ || now_ >= loop.due; });
  loop.waiting = false;
  return !shutdown_;
}

void LockstepTime::advanceTo(TimestampNs toNs, const std::function<void(TimestampNs)>& publish) {
  std::unique_lock lock(mutex_);
  for (;;) {
    advancerCv_.wait(lock, [&] { return shutdown_ || idle(); });
    if (shutdown_ || now_ >= toNs) break;
    TimestampNs next = toNs;
    for (const Loop& l : loops_)
      if (l.attached) next = std::min(next, l.due);
    now_ = next;
    publish(now_);
    loopsCv_.notify_all();
  }
  if (shutdown_) {
    now_ = std::max(now_, toNs);
    publish(now_);
  }
}

}  // namespace imp::haptics
