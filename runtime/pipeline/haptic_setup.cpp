#include "runtime/pipeline/haptic_setup.hpp"

#include <optional>

#include "runtime/core/log.hpp"
#include "runtime/haptics/stepped_time.hpp"

namespace imp::pipeline {

std::shared_ptr<SteppedClock> steppedHapticClock(Rig& rig) {
  auto clock = rig.context.shared<SteppedClock>(kHapticSteppedClockKey, []() -> Result<std::shared_ptr<SteppedClock>> {
    return fail(ErrorCode::NotFound, "no stepped clock");
  });
  return clock ? *clock : nullptr;
}

PaceTo hapticPace(Rig& rig) {
  auto clock = steppedHapticClock(rig);
  if (!clock) return {};
  // From where the clock stands at the first read (t = 0).
  return [clock, start = std::optional<double>()](double sinceStartS) mutable {
    if (!start) start = clock->now();
    clock->advanceTo(*start + sinceStartS);
  };
}

std::shared_ptr<haptics::TimeSource> hapticTime(Rig& rig) {
  if (auto clock = steppedHapticClock(rig)) return std::make_shared<haptics::SteppedTime>(clock);
  return std::make_shared<haptics::MonotonicTime>();
}

Result<std::shared_ptr<haptics::HapticLoop>> makeHapticLoop(const ParamNode& config, Rig& rig,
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

}  // namespace imp::pipeline
