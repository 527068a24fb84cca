#pragma once
// What the FMU and TCP backends share: the event queue in (single producer: the frame loop),
// the latest-state slot out (single reader: the frame loop), health with its reason, counters.
#include <atomic>
#include <mutex>

#include "runtime/behavior/behavior.hpp"
#include "runtime/core/spsc_queue.hpp"
#include "runtime/core/triple_buffer.hpp"

namespace imp::behavior {

class BehaviorBase : public Behavior {
 public:
  using Behavior::send;
  Result<std::uint64_t> send(int eventId, double value = 1.0, TimestampNs timestampNs = 0) override;
  bool latest(StateSnapshot& out) override;
  Health health() const override;

  static constexpr std::size_t kQueueCapacity = 1024;

 protected:
  void setHealth(HealthState state, std::string reason);
  // Called by send() after a successful push (TCP wakes its poll loop here).
  virtual void onQueued() {}
  // The slots sized for `states` values (NaN until the model says otherwise).
  void resetState(std::size_t states);

  SpscQueue<Event> queue_{kQueueCapacity};
  TripleBuffer<StateSnapshot> state_;
  std::atomic<HealthState> healthState_{HealthState::Stopped};
  std::atomic<std::uint64_t> nextSeq_{1}, sent_{0}, delivered_{0}, lost_{0};

 private:
  mutable std::mutex reasonMutex_;
  std::string reason_;
};

}  // namespace imp::behavior
