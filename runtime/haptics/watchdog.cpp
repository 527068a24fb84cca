#include "runtime/haptics/watchdog.hpp"

#include <algorithm>

#include "runtime/haptics/tick_clock.hpp"

namespace imp::haptics {
namespace {

constexpr TimestampNs kMinSleepNs = 50'000;     // no busy wake-ups on a wrong deadline
constexpr TimestampNs kWhileStalledNs = 100'000;  // how soon a recovery is noticed

}  // namespace

BeatView view(const Heartbeat& beat) {
  const std::uint64_t ended = beat.ended.load(std::memory_order_acquire);
  const std::uint64_t begun = beat.begun.load(std::memory_order_acquire);
  return {begun > 0, begun != ended, beat.lastBegin.load(std::memory_order_relaxed)};
}

TimestampNs stallDeadline(const BeatView& beat, const StallRule& rule) {
  return beat.lastBegin + rule.stallNs + (beat.running ? 0 : rule.periodNs);
}

bool stalledAt(const BeatView& beat, TimestampNs now, const StallRule& rule) {
  return beat.begun && now > stallDeadline(beat, rule);
}

void Watchdog::trip(bool servo, TimestampNs onset, TimestampNs now) {
  ch_.safety.zeroedAt.store(now, std::memory_order_relaxed);  // published by the trips' release below
  ch_.safety.stalled.store(true, std::memory_order_release);
  ch_.safety.trips.fetch_add(1, std::memory_order_acq_rel);
  (servo ? ch_.safety.servoStalls : ch_.safety.physicsStalls).fetch_add(1, std::memory_order_relaxed);
  (void)device_.commandForce(Eigen::Vector3d::Zero());
  records_[count_ % kRecords] = {servo, onset, monotonicNowNs()};
  ++count_;
}

TimestampNs Watchdog::check(TimestampNs now) {
  const BeatView servo = view(ch_.servoBeat), physics = view(ch_.physicsBeat);
  const bool servoStalled = stalledAt(servo, now, servo_);
  const bool physicsStalled = stalledAt(physics, now, physics_);
  const bool stalled = ch_.safety.stalled.load(std::memory_order_acquire);
  if ((servoStalled || physicsStalled) && !stalled) {
    const BeatView& b = servoStalled ? servo : physics;
    const StallRule& r = servoStalled ? servo_ : physics_;
    trip(servoStalled, b.running ? b.lastBegin : b.lastBegin + r.periodNs, now);
  } else if (!servoStalled && !physicsStalled && stalled) {
    ch_.safety.stalled.store(false, std::memory_order_release);  // the servo ramps up from here
  }
  if (servoStalled || physicsStalled) return now + kWhileStalledNs;
  TimestampNs next = now + 1'000'000'000;
  if (servo.begun) next = std::min(next, stallDeadline(servo, servo_) + 1);
  if (physics.begun) next = std::min(next, stallDeadline(physics, physics_) + 1);
  if (!servo.begun || !physics.begun) next = std::min(next, now + servo_.periodNs);
  return std::max(next, now + kMinSleepNs);
}

void Watchdog::run(const std::atomic<bool>& stop) {
  MonotonicTickClock clock;
  while (!stop.load(std::memory_order_relaxed)) clock.sleepUntil(check(clock.now()));
}

}  // namespace imp::haptics
