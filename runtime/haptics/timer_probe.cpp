#include "runtime/haptics/timer_probe.hpp"

#include <cmath>

#include "runtime/haptics/tick_clock.hpp"

namespace imp::haptics {

void TimerProbe::start(double hz, const RealtimeSettings& realtime, std::size_t maxPeriods) {
  (void)stop();
  result_ = {};
  result_.periodsUs.resize(maxPeriods);
  count_ = 0;
  stop_ = false;
  const auto periodNs = static_cast<long long>(std::llround(1e9 / (hz > 0 ? hz : 1000)));
  thread_ = std::thread([this, periodNs] { run(periodNs); });
  if (realtime.enabled) result_.realtime = makeRealtime(thread_, realtime.priority, result_.detail);
  else result_.detail = "haptics.realtime.enabled is false";
}

void TimerProbe::run(long long periodNs) {
  MonotonicTickClock clock;
  TimestampNs next = clock.now() + periodNs, last = 0;
  while (!stop_.load(std::memory_order_relaxed)) {
    if (!clock.sleepUntil(next)) break;
    const TimestampNs now = clock.now();
    if (last != 0 && count_ < result_.periodsUs.size())
      result_.periodsUs[count_++] = static_cast<double>(now - last) / 1e3;
    last = now;
    next += periodNs;  // on the grid of absolute deadlines, missed ones skipped: as the servo loop
    if (next <= now) next += ((now - next) / periodNs + 1) * periodNs;
  }
}

TimerProbeResult TimerProbe::stop() {
  if (!thread_.joinable()) return {};
  stop_ = true;
  thread_.join();
  result_.periodsUs.resize(count_);
  return std::move(result_);
}

}  // namespace imp::haptics
