#pragma once
// The machine's own floor under the servo's timing: a thread that does nothing but
// sleep to its next period on CLOCK_MONOTONIC (absolute, as the servo loop sleeps) at
// the servo's priority, and measures each period. Run beside the same load without the
// haptic loop, it tells what the machine - the scheduler, the hypervisor, the other
// load - costs a 1 kHz thread apart from what the servo's own tick costs.
#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "runtime/haptics/realtime.hpp"

namespace imp::haptics {

struct TimerProbeResult {
  std::vector<double> periodsUs;  // one per wake-up after the first
  bool realtime = false;          // SCHED_FIFO was granted
  std::string detail;             // why not, when it was not
};

class TimerProbe {
 public:
  TimerProbe() = default;
  TimerProbe(const TimerProbe&) = delete;
  TimerProbe& operator=(const TimerProbe&) = delete;
  ~TimerProbe() { (void)stop(); }

  // Starts the thread at `hz`, with room for `maxPeriods` periods (no allocation while it
  // runs; later periods are not kept).
  void start(double hz, const RealtimeSettings& realtime, std::size_t maxPeriods);
  // Joins the thread and hands over what it measured (empty when it never ran).
  TimerProbeResult stop();

 private:
  void run(long long periodNs);

  std::thread thread_;
  std::atomic<bool> stop_{false};
  TimerProbeResult result_;
  std::size_t count_ = 0;
};

}  // namespace imp::haptics
