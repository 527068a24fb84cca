#include "runtime/haptics/servo_loop.hpp"

#include <algorithm>

namespace imp::haptics {

ServoLoop::ServoLoop(HapticDevice& device, const ServoSettings& settings, LoopChannels& channels,
                     std::function<void(std::uint64_t)> afterRead)
    : device_(device),
      s_(settings),
      ch_(channels),
      afterRead_(std::move(afterRead)),
      periodNs_(static_cast<TimestampNs>(1e9 / settings.hz + 0.5)),
      ramp_(settings.rampS),
      periods_(settings.historySamples),
      wakeLate_(settings.historySamples),
      work_(settings.historySamples) {}

// The coupling towards the tool point, which is extrapolated by its velocity to now
// (the physics runs at its own rate) and kept inside the device's workspace; zero
// while the physics is stale or the watchdog has seen a stall, and ramped up after.
Eigen::Vector3d ServoLoop::couplingOnHandle(TimestampNs now, const HapticState& state, const ToolSample& tool) {
  const std::uint64_t trips = ch_.safety.trips.load(std::memory_order_acquire);
  const bool fresh = tool.valid && now - tool.timestamp <= s_.toolStaleNs;
  const bool healthy = fresh && !ch_.safety.stalled.load(std::memory_order_acquire) && trips == tripsSeen_;
  tripsSeen_ = trips;
  if (tool.valid) {
    const double ahead = nsToSeconds(std::clamp<TimestampNs>(now - tool.timestamp, 0, s_.maxExtrapolationNs));
    toolPosition_ = tool.tool.pose.translation() + tool.tool.velocity * ahead;
  }
  forceOn_ = healthy;
  if (!healthy) {
    ramp_.restart();
    return Eigen::Vector3d::Zero();
  }
  const Eigen::Isometry3d T_base_board = s_.T_board_base.inverse();
  const Eigen::Vector3d target = clampToWorkspace(T_base_board * toolPosition_, device_.limits());
  const Eigen::Vector3d toolVelocity = T_base_board.linear() * tool.tool.velocity;
  const Eigen::Vector3d f =
      couplingForce(s_.gains, state.T_base_tip.translation(), state.tipVelocity, target, toolVelocity);
  return f * ramp_.scale(now);
}

void ServoLoop::tick(TimestampNs now) {
  ch_.servoBeat.begin(now);
  if (lastTick_ >= 0) periods_.push(static_cast<float>(static_cast<double>(now - lastTick_) * 1e-3));
  lastTick_ = now;
  const std::uint64_t tick = counters_.ticks.fetch_add(1, std::memory_order_relaxed) + 1;
  // The force held since the last command is the impulse the user got; the tool gets its
  // opposite. If the watchdog zeroed the force since (a stall), it was held until then only:
  // counted to this tick, a 200 ms stall at 3.3 N kicked the tool with 0.66 N s the hand
  // never got, in one physics step (issue 29).
  if (lastCommand_ >= 0) {
    TimestampNs heldUntil = now;
    if (ch_.safety.trips.load(std::memory_order_acquire) != tripsSeen_)
      heldUntil = std::clamp(ch_.safety.zeroedAt.load(std::memory_order_relaxed), lastCommand_, now);
    impulseBoard_ += s_.T_board_base.linear() * lastAppliedBase_ * nsToSeconds(heldUntil - lastCommand_);
  }
  auto state = device_.readState();
  if (afterRead_) afterRead_(tick);
  if (!state) {
    counters_.readErrors.fetch_add(1, std::memory_order_relaxed);
    counters_.lastErrorCode.store(static_cast<int>(state.error().code), std::memory_order_relaxed);
    ramp_.restart();
    forceOn_ = false;
    lastAppliedBase_.setZero();
    if (auto zero = device_.commandForce(Eigen::Vector3d::Zero()); !zero)
      counters_.commandErrors.fetch_add(1, std::memory_order_relaxed);
    lastCommand_ = now;
    ch_.servoBeat.end();
    return;
  }
  ch_.tools.refresh();
  const ToolSample& tool = ch_.tools.front();
  Eigen::Vector3d wanted = couplingOnHandle(now, *state, tool);
  // The watchdog may have zeroed the force while this tick was stalled: it stays zero.
  if (ch_.safety.stalled.load(std::memory_order_acquire)) wanted.setZero(), forceOn_ = false;
  const double limit = device_.limits().maxForceN;
  if (wanted.norm() > limit) counters_.saturatedTicks.fetch_add(1, std::memory_order_relaxed);
  auto applied = device_.commandForce(wanted);  // the HAL's clamp: the only path a force takes
  Eigen::Vector3d appliedBase = Eigen::Vector3d::Zero();
  if (applied) {
    appliedBase = *applied;
  } else {
    counters_.commandErrors.fetch_add(1, std::memory_order_relaxed);
    counters_.lastErrorCode.store(static_cast<int>(applied.error().code), std::memory_order_relaxed);
  }
  lastAppliedBase_ = appliedBase;
  lastCommand_ = now;
  publish(now, *state, tool, appliedBase);
  ch_.servoBeat.end();
}

void ServoLoop::publish(TimestampNs now, const HapticState& state, const ToolSample& tool,
                        const Eigen::Vector3d& appliedBase) {
  const Eigen::Isometry3d T_board_handle = s_.T_board_base * state.T_base_tip;
  HandleSample& h = ch_.handles.back();
  h.valid = true;
  h.timestamp = now;
  h.T_board_handle = T_board_handle;
  h.velocity = s_.T_board_base.linear() * state.tipVelocity;
  h.impulse = impulseBoard_;
  ch_.handles.publish();

  HapticFrame& f = ch_.frames.back();
  f.valid = tool.valid;
  f.timestamp = now;
  f.tick = counters_.ticks.load(std::memory_order_relaxed);
  f.jointCount = state.jointCount;
  f.jointAngles = state.jointAngles;
  f.T_board_base = s_.T_board_base;
  f.T_board_handle = T_board_handle;
  f.T_board_tool = tool.tool.pose;
  f.T_board_tool.translation() = toolPosition_;  // where the coupling pulled towards
  f.separation = T_board_handle.translation() - toolPosition_;
  f.forceN = s_.T_board_base.linear() * appliedBase;
  f.buttons = state.buttons;
  f.forceEnabled = forceOn_;
  f.objectCount = tool.objectCount;
  std::copy_n(tool.objects.begin(), tool.objectCount, f.T_board_objects.begin());
  ch_.frames.publish();
}

void ServoLoop::run(TickClock& clock, const std::atomic<bool>& stop) {
  TimestampNs next = clock.now();
  while (!stop.load(std::memory_order_relaxed)) {
    if (!clock.sleepUntil(next)) break;
    const TimestampNs now = clock.now();
    tick(now);
    wakeLate_.push(static_cast<float>(static_cast<double>(now - next) * 1e-3));
    work_.push(static_cast<float>(static_cast<double>(clock.now() - now) * 1e-3));
    // On the grid of absolute deadlines; ticks missed (a stall) are skipped, not burst.
    next += periodNs_;
    if (next <= now) next += ((now - next) / periodNs_ + 1) * periodNs_;
  }
  (void)device_.commandForce(Eigen::Vector3d::Zero());
}

}  // namespace imp::haptics
