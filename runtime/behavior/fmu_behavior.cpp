#include "runtime/behavior/fmu_behavior.hpp"

#include <cmath>
#include <ctime>

#include "runtime/core/log.hpp"

namespace imp::behavior {

namespace {

bool writable(const ScalarVariable& v) {
  return v.causality == Causality::Input ||
         (v.causality == Causality::Parameter && v.variability == Variability::Tunable);
}

}  // namespace

Result<std::unique_ptr<FmuBehavior>> FmuBehavior::create(const BehaviorConfig& config) {
  std::unique_ptr<FmuBehavior> b(new FmuBehavior());
  b->config_ = config;
  FmuOptions options;
  options.instanceName = "behavior";
  auto fmu = FmuSimulation::open(config.fmuPath, options);
  if (!fmu) return fail(fmu.error().code, config.where + ": " + fmu.error().message);
  b->fmu_ = std::move(*fmu);
  const std::string& label = b->fmu_->label();

  for (const auto& e : config.events) {
    const ScalarVariable* var = b->fmu_->model().find(e.variable);
    if (var == nullptr)
      return fail(ErrorCode::NotFound, e.where + ": FMU '" + label + "' has no variable '" + e.variable + "'");
    if (!writable(*var))
      return fail(ErrorCode::InvalidArgument, e.where + ": variable '" + e.variable + "' of FMU '" + label +
                                                  "' is " + toString(var->causality) + ", not an input");
    if (var->type == VarType::String)
      return fail(ErrorCode::InvalidArgument, e.where + ": variable '" + e.variable + "' is a String");
    EventMode mode = e.mode;
    if (mode == EventMode::Auto) mode = var->type == VarType::Integer ? EventMode::Add : EventMode::Set;
    auto current = b->fmu_->get(*var);
    if (!current) return std::unexpected(current.error());
    b->events_.push_back({var, mode, *current});
    b->eventNames_.push_back(e.event);
  }

  std::vector<const ScalarVariable*> stateVars;
  if (config.states.empty()) {
    for (const auto* v : b->fmu_->model().outputs())
      if (v->type != VarType::String) {
        stateVars.push_back(v);
        b->stateNames_.push_back(v->name);
      }
  }
  for (const auto& s : config.states) {
    const ScalarVariable* var = b->fmu_->model().find(s.variable);
    if (var == nullptr)
      return fail(ErrorCode::NotFound, s.where + ": FMU '" + label + "' has no variable '" + s.variable + "'");
    if (var->type == VarType::String)
      return fail(ErrorCode::InvalidArgument, s.where + ": variable '" + s.variable + "' is a String, not a state value");
    stateVars.push_back(var);
    b->stateNames_.push_back(s.state);
  }
  b->fmu_->bindOutputs(stateVars);
  b->resetState(stateVars.size());
  return b;
}

FmuBehavior::~FmuBehavior() { stop(); }

Status FmuBehavior::start() {
  if (thread_.joinable()) return fail(ErrorCode::InvalidState, "behaviour already running");
  if (healthState_.load() == HealthState::Failed) return fail(ErrorCode::InvalidState, health().reason);
  // The initial state (after initialization) is visible before the first step.
  StateSnapshot& s = state_.back();
  if (auto r = fmu_->readOutputs(s.values); !r) {
    setHealth(HealthState::Failed, r.error().message);
    return r;
  }
  s.simTime = fmu_->time();
  s.publishedNs = monotonicNowNs();
  state_.publish();
  stopRequested_ = false;
  setHealth(HealthState::Running, "");
  thread_ = std::thread([this] { run(); });
  return {};
}

void FmuBehavior::stop() {
  stopRequested_ = true;
  if (thread_.joinable()) thread_.join();
  if (healthState_.load() == HealthState::Running) setHealth(HealthState::Stopped, "");
}

BehaviorStats FmuBehavior::stats() const {
  return {sent_.load(), delivered_.load(), lost_.load(), steps_.load(), skipped_.load()};
}

Status FmuBehavior::stepOnce(double h) {
  Event e;
  while (queue_.tryPop(e)) {
    Binding& b = events_[static_cast<std::size_t>(e.id)];
    b.value = b.mode == EventMode::Add ? b.value + e.value : e.value;
    if (auto s = fmu_->set(*b.var, b.value); !s) return s;
    lastApplied_ = e.seq;
    delivered_.fetch_add(1, std::memory_order_relaxed);
  }
  if (auto s = fmu_->step(h); !s) return s;
  StateSnapshot& snap = state_.back();
  if (auto s = fmu_->readOutputs(snap.values); !s) return s;
  snap.step = steps_.fetch_add(1, std::memory_order_relaxed) + 1;
  snap.simTime = fmu_->time();
  snap.lastEventSeq = lastApplied_;
  snap.publishedNs = monotonicNowNs();
  state_.publish();
  return {};
}

void FmuBehavior::run() {
  static auto log = imp::log::get("behavior");
  const TimestampNs stepNs = secondsToNs(config_.step);
  const TimestampNs maxLag = stepNs * std::max(1, config_.catchUpSteps);
  TimestampNs next = monotonicNowNs() + stepNs;  // step k ends at real time start + k*h
  TimestampNs lastWarnNs = 0;
  while (!stopRequested_.load(std::memory_order_relaxed)) {
    timespec ts{static_cast<time_t>(next / 1'000'000'000), static_cast<long>(next % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    if (stopRequested_.load(std::memory_order_relaxed)) break;
    if (auto s = stepOnce(config_.step); !s) {
      log->error("behaviour failed: {}", s.error().message);
      setHealth(HealthState::Failed, s.error().message);
      return;
    }
    next += stepNs;
    const TimestampNs lag = monotonicNowNs() - next;
    if (lag > maxLag) {
      // Too far behind to catch up without freezing the picture: drop the backlog, count it.
      const auto dropped = static_cast<std::uint64_t>(lag / stepNs);
      skipped_.fetch_add(dropped, std::memory_order_relaxed);
      next += static_cast<TimestampNs>(dropped) * stepNs;
      if (const TimestampNs now = monotonicNowNs(); now - lastWarnNs >= 1'000'000'000) {  // once a second at most
        log->warn("behaviour stepper is late: {} steps skipped so far (the FMU is slower than real time?)",
                  skipped_.load());
        lastWarnNs = now;
      }
    }
  }
}

}  // namespace imp::behavior
