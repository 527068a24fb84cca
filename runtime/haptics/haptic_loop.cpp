#include "runtime/haptics/haptic_loop.hpp"

#include "hal/servo_rate.hpp"

namespace imp::haptics {

HapticLoop::HapticLoop(HapticDevice& device, HapticsConfig config, std::shared_ptr<TimeSource> time)
    : device_(device), config_(std::move(config)), time_(std::move(time)) {}

Result<std::unique_ptr<HapticLoop>> HapticLoop::create(HapticDevice& device, HapticsConfig config,
                                                       std::shared_ptr<TimeSource> time, LoopSeams seams) {
  const double hz = config.servoHz > 0 ? config.servoHz : device.limits().nominalServoHz;
  if (!servoHzInRange(hz))
    return fail(ErrorCode::InvalidArgument, "haptics: the servo rate " + servoHzRangeText() + " (the device says " +
                                                std::to_string(hz) + "; set haptics.servo_hz)");
  if (!(device.limits().maxForceN > 0))
    return fail(ErrorCode::InvalidArgument, "haptics: the haptic device renders no force (max force 0)");
  auto world = PhysicsWorld::create(config.scene);
  if (!world) return std::unexpected(world.error());
  std::unique_ptr<HapticLoop> loop(new HapticLoop(device, std::move(config), std::move(time)));
  loop->servoHz_ = hz;
  const HapticsConfig& c = loop->config_;
  const auto history = [&](double rate) { return static_cast<std::size_t>(c.historyS * rate); };
  loop->channels_.resetSlots();
  const TimestampNs physicsPeriod = static_cast<TimestampNs>(1e9 / c.physicsHz + 0.5);
  const TimestampNs physicsStall = static_cast<TimestampNs>(c.watchdog.physicsStallMs * 1e6);
  ServoSettings servo{hz, c.coupling, c.rampS, c.calibration.T_board_base, physicsPeriod + physicsStall,
                      2 * physicsPeriod, history(hz)};
  loop->servo_ = std::make_unique<ServoLoop>(device, servo, loop->channels_, std::move(seams.servoAfterRead));
  loop->physics_ = std::make_unique<PhysicsLoop>(std::move(*world), c.physicsHz, c.coupling, loop->channels_,
                                                 history(c.physicsHz), std::move(seams.physicsAfterStep));
  const StallRule servoRule{loop->servo_->periodNs(), static_cast<TimestampNs>(c.watchdog.servoStallMs * 1e6)};
  const StallRule physicsRule{physicsPeriod, physicsStall};
  loop->watchdog_ = std::make_unique<Watchdog>(device, loop->channels_, servoRule, physicsRule);
  return loop;
}

HapticLoop::~HapticLoop() { stop(); }

Status HapticLoop::start() {
  if (started_) return fail(ErrorCode::InvalidState, "haptics: the loop was started already (make a new one)");
  if (device_.state() != DeviceState::Running)
    return fail(ErrorCode::InvalidState, "haptics: the haptic device is not running");
  started_ = true;
  // Lockstep: the physics' ticks fall between the servo's, so the two never run at once.
  servoClock_ = time_->clock(0);
  physicsClock_ = time_->clock(servo_->periodNs() / 2);
  if (!servoClock_ || !physicsClock_) return fail(ErrorCode::Internal, "haptics: no clock for the loops");
  if (!time_->simulated() && config_.realtime.enabled && config_.realtime.lockMemory) {
    std::string why;
    realtime_.memoryLocked = lockAllMemory(why);
    if (!realtime_.memoryLocked) realtime_.detail = why;
  }
  physicsThread_ = std::thread([this] { physics_->run(*physicsClock_, stop_); });
  servoThread_ = std::thread([this] { servo_->run(*servoClock_, stop_); });
  if (!time_->simulated()) watchdogThread_ = std::thread([this] { watchdog_->run(watchdogStop_); });
  running_ = true;
  askForRealtime();
  return {};
}

void HapticLoop::askForRealtime() {
  realtime_.requested = config_.realtime.enabled && !time_->simulated();
  if (!realtime_.requested) return;
  const int p = config_.realtime.priority;
  std::string why;
  realtime_.scheduling = makeRealtime(servoThread_, p, why) && makeRealtime(physicsThread_, p - 10, why) &&
                         makeRealtime(watchdogThread_, p + 5, why);
  if (!realtime_.scheduling) realtime_.detail += (realtime_.detail.empty() ? "" : "; ") + why;
  if (!realtime_.scheduling || (config_.realtime.lockMemory && !realtime_.memoryLocked))
    log_->warn("haptic loop runs without full real-time support ({}); servo periods may jitter", realtime_.detail);
  else
    log_->info("haptic loop: SCHED_FIFO {} (servo), memory locked", p);
}

void HapticLoop::stop() {
  if (!running_) return;
  // The watchdog first: loops that stop on purpose are not stalls.
  watchdogStop_ = true;
  if (watchdogThread_.joinable()) watchdogThread_.join();
  stop_ = true;
  time_->shutdown();
  servoThread_.join();
  physicsThread_.join();
  (void)device_.commandForce(Eigen::Vector3d::Zero());
  servoClock_.reset();
  physicsClock_.reset();
  running_ = false;
}

const HapticFrame& HapticLoop::latest() {
  channels_.frames.refresh();
  return channels_.frames.front();
}

void HapticLoop::reportNews() {
  const ServoCounters& c = servo_->counters();
  const std::uint64_t errors = c.readErrors.load() + c.commandErrors.load();
  if (errors > reportedErrors_) {
    log_->warn("haptic device: {} errors so far (last: {}); forces are off while it fails", errors,
               toString(static_cast<ErrorCode>(c.lastErrorCode.load())));
    reportedErrors_ = errors;
  }
  const std::uint64_t stalls = channels_.safety.trips.load();
  if (stalls > reportedStalls_) {
    log_->warn("haptic watchdog: {} stalls so far ({} servo, {} physics); force zeroed, then ramped up", stalls,
               channels_.safety.servoStalls.load(), channels_.safety.physicsStalls.load());
    reportedStalls_ = stalls;
  }
}

HapticStats HapticLoop::stats() const {
  HapticStats s;
  s.simulatedTime = time_->simulated();
  s.servoHz = servoHz_;
  s.physicsHz = config_.physicsHz;
  const ServoCounters& c = servo_->counters();
  const PhysicsCounters& p = physics_->counters();
  s.servoTicks = c.ticks.load();
  s.physicsSteps = p.steps.load();
  const TimestampNs first = p.firstStep.load(), last = p.lastStep.load();
  if (s.physicsSteps > 1 && last > first) s.physicsMeasuredHz = static_cast<double>(s.physicsSteps - 1) / nsToSeconds(last - first);
  s.forceAudit = device_.forceAudit();  // scoring: what the device itself saw told
  s.saturatedTicks = c.saturatedTicks.load();
  s.readErrors = c.readErrors.load();
  s.commandErrors = c.commandErrors.load();
  s.servoStalls = channels_.safety.servoStalls.load();
  s.physicsStalls = channels_.safety.physicsStalls.load();
  s.maxPenetrationMm = p.maxPenetrationM.load() * 1e3;
  s.maxObjectPenetrationMm = p.maxObjectPenetrationM.load() * 1e3;
  s.realtime = realtime_;
  if (!running_) {
    s.servoPeriodUs = servo_->periodsUs().values();
    s.servoWakeLateUs = servo_->wakeLateUs().values();
    s.servoTickUs = servo_->tickUs().values();
    s.physicsStepMs = physics_->stepMs().values();
    for (int i = 0; i < watchdog_->recordCount(); ++i) s.stalls.push_back(watchdog_->record(i));
  }
  return s;
}

}  // namespace imp::haptics
