#include "runtime/app/haptics_setup.hpp"

#include <cmath>
#include <optional>

#include "runtime/core/log.hpp"
#include "runtime/haptics/lockstep_time.hpp"
#include "sim_devices/sim_clock.hpp"
#include "sim_devices/sim_haptic.hpp"

namespace imp::app {
namespace {

// Lockstep time driven by the simulated clock: the sim camera's advance to the next
// frame goes through here and moves time one haptic tick at a time.
class SimPacedTime final : public haptics::TimeSource, public sim::SimClock::FastFollower {
 public:
  explicit SimPacedTime(std::shared_ptr<sim::SimClock> clock)
      : clock_(std::move(clock)), time_(secondsToNs(clock_->now())) {
    clock_->setFollower(this);
  }
  ~SimPacedTime() override { clock_->setFollower(nullptr); }

  std::unique_ptr<haptics::TickClock> clock(TimestampNs phaseNs) override { return time_.clock(phaseNs); }
  bool simulated() const override { return true; }
  void shutdown() override { time_.shutdown(); }

  void advance(sim::SimClock& clock, double toS) override {
    // The sim devices count whole nanoseconds from these seconds: 100 ns over the tick
    // keeps a step due at exactly this tick from rounding down to the one before.
    time_.advanceTo(std::llround(toS * 1e9), [&](TimestampNs t) { clock.moveTo(nsToSeconds(t + 100)); });
  }

 private:
  std::shared_ptr<sim::SimClock> clock_;
  haptics::LockstepTime time_;
};

}  // namespace

std::shared_ptr<sim::SimClock> fastSimClock(pipeline::Rig& rig) {
  // The simulated arm says so in the rig's context (sim_haptic.hpp); a real device does not.
  if (rig.context.find<sim::SimHapticFacts>(sim::kSimHapticKey) == nullptr) return nullptr;
  auto clock = rig.context.shared<sim::SimClock>("sim.clock", []() -> Result<std::shared_ptr<sim::SimClock>> {
    return fail(ErrorCode::NotFound, "no simulated clock");
  });
  if (!clock || (*clock)->realtime()) return nullptr;
  return *clock;
}

pipeline::PaceTo simPace(pipeline::Rig& rig) {
  auto clock = fastSimClock(rig);
  if (!clock) return {};
  // From where the clock stands at the first read (t = 0).
  return [clock, start = std::optional<double>()](double sinceStartS) mutable {
    if (!start) start = clock->now();
    clock->advanceTo(*start + sinceStartS);
  };
}

std::shared_ptr<haptics::TimeSource> hapticTime(pipeline::Rig& rig) {
  if (auto clock = fastSimClock(rig)) return std::make_shared<SimPacedTime>(clock);
  return std::make_shared<haptics::MonotonicTime>();
}

Result<std::shared_ptr<haptics::HapticLoop>> makeHapticLoop(const ParamNode& config, pipeline::Rig& rig,
                                                            haptics::LoopSeams seams) {
  const ParamNode* section = config.find("haptics");
  if (section == nullptr || section->isNull()) return nullptr;
  auto parsed = haptics::parseHapticsConfig(*section);
  if (!parsed) return std::unexpected(parsed.error());
  if (!rig.haptic || !(rig.haptic->limits().maxForceN > 0)) {
    log::get("haptics")->warn("{}: the rig has no haptic device that renders force; the haptic loop does not run",
                              section->where());
    return nullptr;
  }
  auto loop = haptics::HapticLoop::create(*rig.haptic, std::move(*parsed), hapticTime(rig), std::move(seams));
  if (!loop) return section->error(loop.error().message, loop.error().code);
  return std::shared_ptr<haptics::HapticLoop>(std::move(*loop));
}

}  // namespace imp::app
