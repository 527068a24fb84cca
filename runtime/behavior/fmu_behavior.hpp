#pragma once
// Behavior backed by an FMU on its own thread, stepping at a fixed step locked to
// CLOCK_MONOTONIC (real time). Per step: apply pending events (Set*), fmi2DoStep, read every
// mapped state (Get*), publish the snapshot. An FMU error marks the behaviour Failed with the
// reason; the rest of the runtime keeps running.
#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

#include "runtime/behavior/behavior.hpp"
#include "runtime/behavior/behavior_config.hpp"
#include "runtime/behavior/fmu_simulation.hpp"
#include "runtime/behavior/spsc_queue.hpp"
#include "runtime/behavior/triple_buffer.hpp"

namespace imp::behavior {

class FmuBehavior final : public Behavior {
 public:
  // Opens and initializes the FMU and checks every mapping against it (errors name the
  // config key and the variable), so a bad mapping fails at start-up, not mid-run.
  static Result<std::unique_ptr<FmuBehavior>> create(const BehaviorConfig& config);
  ~FmuBehavior() override;

  Status start() override;
  void stop() override;
  Result<std::uint64_t> send(int eventId, double value = 1.0, TimestampNs timestampNs = 0) override;
  using Behavior::send;
  bool latest(StateSnapshot& out) override;
  Health health() const override;
  BehaviorStats stats() const override;

  static constexpr std::size_t kQueueCapacity = 1024;

 private:
  struct Binding {
    const ScalarVariable* var = nullptr;
    EventMode mode = EventMode::Set;
    double value = 0.0;  // the variable's current value (add mode accumulates here)
  };
  FmuBehavior() = default;
  void run();
  Status stepOnce(double h);
  void setHealth(HealthState state, std::string reason);

  BehaviorConfig config_;
  std::unique_ptr<FmuSimulation> fmu_;
  std::vector<Binding> events_;
  SpscQueue<Event, kQueueCapacity> queue_;
  TripleBuffer<StateSnapshot> state_;
  std::thread thread_;
  std::atomic<bool> stopRequested_{false};
  std::atomic<HealthState> healthState_{HealthState::Stopped};
  mutable std::mutex reasonMutex_;
  std::string reason_;
  std::atomic<std::uint64_t> nextSeq_{1}, sent_{0}, delivered_{0}, lost_{0}, steps_{0}, skipped_{0};
  std::uint64_t lastApplied_ = 0;
};

}  // namespace imp::behavior
