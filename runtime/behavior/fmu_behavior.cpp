#include "runtime/behavior/fmu_behavior.hpp"

#include <cmath>
#include <ctime>

#include "runtime/behavior/fmu_values.hpp"
#include "runtime/core/log.hpp"

namespace imp::behavior {

Result<std::unique_ptr<FmuBehavior>> FmuBehavior::create(const BehaviorConfig& config) {
  std::unique_ptr<FmuBehavior> b(new FmuBehavior());
  b->config_ = config;
  FmuOptions options;
  options.instanceName = "behavior";
  options.stepFault = config.fault;
  auto fmu = FmuSimulation::open(config.fmuPath, options);
  if (!fmu) return fail(fmu.error().code, config.where + ": " + fmu.error().message);
  b->fmu_ = std::move(*fmu);
  const std::string& label = b->fmu_->label();

  for (const auto& e : config.events) {
    const ScalarVariable* var = b->fmu_->model().find(e.variable);
    if (var == nullptr)
      return fail(ErrorCode::NotFound, e.where + ": FMU '" + label + "' has no variable '" + e.variable + "'");
    if (auto s = checkSettable(*var, true); !s)
      return fail(ErrorCode::InvalidArgument, e.where + ": FMU '" + label + "': " + s.error().message +
                                                  ", so events cannot set it");
    if (var->type == VarType::String)
      return fail(ErrorCode::InvalidArgument, e.where + ": variable '" + e.variable + "' is a String");
    EventMode mode = e.mode;
    if (mode == EventMode::Auto) mode = var->type == VarType::Integer ? EventMode::Add : EventMode::Set;
    auto current = b->fmu_->get(*var);
    if (!current) return std::unexpected(current.error());
    if (mode == EventMode::Detents && var->type != VarType::Integer)
      return fail(ErrorCode::InvalidArgument, e.where + ": mode detents drives a signed detent counter, and '" +
                                                  e.variable + "' is not an Integer");
    b->events_.push_back({var, mode, *current, DetentCounter(e)});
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
  b->startTime_ = b->fmu_->time();
  return b;
}

FmuBehavior::~FmuBehavior() { stop(); }

Status FmuBehavior::start() {
  if (thread_.joinable()) return fail(ErrorCode::InvalidState, "behaviour already running");
  if (healthState_.load() == HealthState::Failed || ended_.load())
    return fail(ErrorCode::InvalidState, health().reason);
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
  if (ended_.load()) {  // an event sent while the model was ending: this thread is the only consumer now
    Event e;
    while (queue_.tryPop(e)) lost_.fetch_add(1, std::memory_order_relaxed);
  }
  if (healthState_.load() == HealthState::Running) setHealth(HealthState::Stopped, "");
}

BehaviorStats FmuBehavior::stats() const {
  return {sent_.load(), delivered_.load(), lost_.load(), steps_.load(), skipped_.load()};
}

Result<std::uint64_t> FmuBehavior::send(int eventId, double value, TimestampNs timestampNs) {
  if (ended_.load(std::memory_order_relaxed))
    return fail(ErrorCode::InvalidState, "behaviour stopped: " + health().reason);
  return BehaviorBase::send(eventId, value, timestampNs);
}

Result<StepEnd> FmuBehavior::stepOnce(double h) {
  Event e;
  while (queue_.tryPop(e)) {
    Binding& b = events_[static_cast<std::size_t>(e.id)];
    if (b.mode == EventMode::Detents) b.value += b.detents.delta(e.value);
    else b.value = b.mode == EventMode::Add ? b.value + e.value : e.value;
    if (auto s = fmu_->set(*b.var, b.value); !s) return std::unexpected(s.error());
    lastApplied_ = e.seq;
    delivered_.fetch_add(1, std::memory_order_relaxed);
  }
  const std::uint64_t k = steps_.load(std::memory_order_relaxed) + 1;
  auto end = fmu_->doStep(h, startTime_ + static_cast<double>(k) * h);
  if (!end) return end;
  // A discarded step's values hold at the last successful time, if the FMU can say which.
  if (end->kind != StepEnd::Kind::Completed && !end->timeKnown) return end;
  StateSnapshot& snap = state_.back();
  if (auto s = fmu_->readOutputs(snap.values); !s) return std::unexpected(s.error());
  snap.step = k;
  steps_.store(k, std::memory_order_relaxed);
  snap.simTime = fmu_->time();
  snap.lastEventSeq = lastApplied_;
  snap.publishedNs = monotonicNowNs();
  state_.publish();
  return end;
}

// Events still queued will never be applied: counted as lost, not dropped silently.
void FmuBehavior::endedByModel(const StepEnd& end) {
  static auto log = imp::log::get("behavior");
  ended_ = true;
  Event e;
  std::uint64_t dropped = 0;
  while (queue_.tryPop(e)) ++dropped;
  lost_.fetch_add(dropped, std::memory_order_relaxed);
  if (end.kind == StepEnd::Kind::Terminated)
    log->info("behaviour stopped by the model: {}", end.reason);
  else
    log->warn("behaviour stopped: {}", end.reason);
  if (dropped > 0) log->warn("{} queued events were not applied (the model had ended)", dropped);
  setHealth(HealthState::Stopped, end.reason);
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
    auto end = stepOnce(config_.step);
    if (!end) {
      log->error("behaviour failed: {}", end.error().message);
      setHealth(HealthState::Failed, end.error().message);
      return;
    }
    if (end->kind != StepEnd::Kind::Completed) {
      endedByModel(*end);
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
