#include "runtime/haptics/stepped_time.hpp"

#include <cmath>

namespace imp::haptics {

SteppedTime::SteppedTime(std::shared_ptr<SteppedClock> clock)
    : clock_(std::move(clock)), time_(secondsToNs(clock_->now())) {
  clock_->setFollower(this);
}

SteppedTime::~SteppedTime() { clock_->setFollower(nullptr); }

void SteppedTime::advance(SteppedClock& clock, double toS) {
  // The sim devices count whole nanoseconds from these seconds: 100 ns over the tick keeps
  // a step due at exactly this tick from rounding down to the one before.
  time_.advanceTo(std::llround(toS * 1e9), [&](TimestampNs t) { clock.moveTo(nsToSeconds(t + 100)); });
}

}  // namespace imp::haptics
