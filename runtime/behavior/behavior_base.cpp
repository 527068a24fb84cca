#include "runtime/behavior/behavior_base.hpp"

#include <cmath>

namespace imp::behavior {

const char* toString(HealthState state) {
  switch (state) {
    case HealthState::Stopped: return "stopped";
    case HealthState::Running: return "running";
    case HealthState::Disconnected: return "disconnected";
    case HealthState::Failed: return "failed";
  }
  return "?";
}

std::optional<int> Behavior::eventId(std::string_view name) const {
  for (std::size_t i = 0; i < eventNames_.size(); ++i)
    if (eventNames_[i] == name) return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> Behavior::stateIndex(std::string_view name) const {
  for (std::size_t i = 0; i < stateNames_.size(); ++i)
    if (stateNames_[i] == name) return static_cast<int>(i);
  return std::nullopt;
}

Result<std::uint64_t> Behavior::send(std::string_view eventName, double value) {
  auto id = eventId(eventName);
  if (!id) return fail(ErrorCode::NotFound, "unknown behaviour event '" + std::string(eventName) + "'");
  return send(*id, value, monotonicNowNs());
}

Result<std::uint64_t> BehaviorBase::send(int eventId, double value, TimestampNs timestampNs) {
  if (eventId < 0 || static_cast<std::size_t>(eventId) >= eventNames_.size())
    return fail(ErrorCode::InvalidArgument, "behaviour event id " + std::to_string(eventId) + " is not mapped");
  if (healthState_.load(std::memory_order_relaxed) == HealthState::Failed)
    return fail(ErrorCode::Disconnected, "behaviour failed: " + health().reason);
  const std::uint64_t seq = nextSeq_.fetch_add(1, std::memory_order_relaxed);
  if (!queue_.tryPush({eventId, value, timestampNs != 0 ? timestampNs : monotonicNowNs(), seq})) {
    lost_.fetch_add(1, std::memory_order_relaxed);
    return fail(ErrorCode::Timeout, "behaviour event queue full (" + std::to_string(kQueueCapacity) + "): event '" +
                                        eventNames_[static_cast<std::size_t>(eventId)] + "' dropped");
  }
  sent_.fetch_add(1, std::memory_order_relaxed);
  onQueued();
  return seq;
}

bool BehaviorBase::latest(StateSnapshot& out) {
  state_.refresh();
  const StateSnapshot& front = state_.front();
  out.step = front.step;
  out.simTime = front.simTime;
  out.publishedNs = front.publishedNs;
  out.lastEventSeq = front.lastEventSeq;
  out.values.assign(front.values.begin(), front.values.end());  // no allocation once `out` is sized
  return front.publishedNs != 0;
}

Health BehaviorBase::health() const {
  std::lock_guard lock(reasonMutex_);
  return {healthState_.load(), reason_};
}

void BehaviorBase::setHealth(HealthState state, std::string reason) {
  std::lock_guard lock(reasonMutex_);
  reason_ = std::move(reason);
  healthState_.store(state);
}

void BehaviorBase::resetState(std::size_t states) {
  StateSnapshot empty;
  empty.values.assign(states, std::nan(""));
  state_.reset(empty);
}

}  // namespace imp::behavior
