#pragma once
// The machine's floor under the servo's timing, in alternating phases (issue 29): the frame
// loop run `phases` times with a bare timer thread (haptics::TimerProbe) in the haptic loop's
// place - at the servo's rate and priority, started on the first frame and stopped on the last,
// so it spans neither set-up nor teardown - and `phases` times with the haptic loop itself,
// probe, servo, probe, servo, ..., each for the same frames under the same background load
// (the camera, the stages). The two never run together: measured beside the servo, the probe
// would share its core and its wake-ups, and count the servo's load as the machine's.
#include <functional>
#include <string>
#include <vector>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"

namespace imp::bench {

struct TimerFloorPhases {
  std::vector<std::vector<double>> probeUs;  // the bare timer's periods, one list per phase
  std::vector<std::vector<double>> servoUs;  // the servo's, one list per phase
  bool realtime = false;                     // SCHED_FIFO was granted to the probe
  std::string detail;                        // why not, when it was not
};

// One phase of each kind: the probe's periods (with its scheduling), the servo's periods.
struct FloorPhaseRunners {
  std::function<Status(TimerFloorPhases&)> probe;  // appends one list to probeUs
  std::function<Status(TimerFloorPhases&)> servo;  // appends one list to servoUs
};

// `phases` of each, alternating, the probe first.
Result<TimerFloorPhases> alternateFloorPhases(int phases, const FloorPhaseRunners& run);

// Both distributions (the pooled periods' quantiles and each phase's p99.9 deviation from the
// nominal period, with their spread), and the servo's jitter over the floor's (the medians of
// the phases'); null when no probe phase measured anything.
json::Json timerFloorJson(const TimerFloorPhases& phases, double nominalUs);

}  // namespace imp::bench
