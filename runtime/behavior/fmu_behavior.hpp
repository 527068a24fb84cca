#pragma once
// Behavior backed by an FMU on its own thread, stepping at a fixed step locked to
// CLOCK_MONOTONIC (real time). Per step: apply pending events (Set*), fmi2DoStep, read every
// mapped state (Get*), publish the snapshot. An FMU error marks the behaviour Failed with the
// reason; a model that ends the run itself (fmi2Discard, FMI 2.0 4.2.3) marks it Stopped with
// the reason, its last state published; the rest of the runtime keeps running either way.
#include <atomic>
#include <memory>
#include <thread>

#include "runtime/behavior/behavior_base.hpp"
#include "runtime/core/behavior_config.hpp"
#include "runtime/behavior/fmu_simulation.hpp"

namespace imp::behavior {

class FmuBehavior final : public BehaviorBase {
 public:
  // Opens and initializes the FMU and checks every mapping against it (errors name the
  // config key and the variable), so a bad mapping fails at start-up, not mid-run.
  static Result<std::unique_ptr<FmuBehavior>> create(const BehaviorConfig& config);
  ~FmuBehavior() override;

  Status start() override;
  void stop() override;
  BehaviorStats stats() const override;
  using BehaviorBase::send;
  // Refused once the model has ended the run: nothing would ever apply the event.
  Result<std::uint64_t> send(int eventId, double value = 1.0, TimestampNs timestampNs = 0) override;

 private:
  struct Binding {
    const ScalarVariable* var = nullptr;
    EventMode mode = EventMode::Set;
    double value = 0.0;  // the variable's current value (add mode accumulates here)
    DetentCounter detents;  // mode detents: the angles -> detents turned
  };
  FmuBehavior() = default;
  void run();
  Result<StepEnd> stepOnce(double h);
  void endedByModel(const StepEnd& end);

  BehaviorConfig config_;
  std::unique_ptr<FmuSimulation> fmu_;
  std::vector<Binding> events_;
  std::thread thread_;
  std::atomic<bool> stopRequested_{false};
  std::atomic<bool> ended_{false};  // the model ended the run (fmi2Discard): it takes no more steps
  double startTime_ = 0.0;          // model time at start: step k ends at startTime_ + k*h
  std::atomic<std::uint64_t> steps_{0}, skipped_{0};
  std::uint64_t lastApplied_ = 0;
};

}  // namespace imp::behavior
