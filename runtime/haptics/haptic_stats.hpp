#pragma once
// What a haptic loop measured: the servo's periods and the physics' step times (from
// the preallocated rings), the rates, and the safety counters. stats.json's `haptics`
// section and `imp bench haptics` are made from it.
#include <optional>
#include <string>
#include <vector>

#include "runtime/core/json.hpp"
#include "runtime/haptics/watchdog.hpp"

namespace imp::haptics {

struct RealtimeReport {
  bool requested = false;
  bool scheduling = false;    // SCHED_FIFO granted to the haptic threads
  bool memoryLocked = false;  // mlockall granted
  std::string detail;         // what was refused, and why
};

struct HapticStats {
  bool simulatedTime = false;  // lockstep: periods are exact by construction
  double servoHz = 0, physicsHz = 0;  // nominal
  std::uint64_t servoTicks = 0, physicsSteps = 0;
  std::vector<double> servoPeriodUs;  // the samples kept, oldest first
  std::vector<double> servoWakeLateUs, servoTickUs;  // per tick: woken after the deadline by, and the tick's work
  std::vector<double> physicsStepMs;
  double physicsMeasuredHz = 0;  // steps over the span of their times
  // What the device was told on every path, against its motors' rating (null: the device
  // cannot see its own output - a real one); its overRating is the force-limit violations.
  std::optional<ForceAudit> forceAudit;
  std::uint64_t saturatedTicks = 0;
  std::uint64_t readErrors = 0, commandErrors = 0;
  std::uint64_t servoStalls = 0, physicsStalls = 0;
  std::vector<StallRecord> stalls;
  double maxPenetrationMm = 0;        // the tool into the counterparts of real objects
  double maxObjectPenetrationMm = 0;  // the tool into the dynamic virtual objects
  RealtimeReport realtime;
};

struct Quantiles {
  double p50 = 0, p99 = 0, p999 = 0, max = 0;
};
Quantiles quantiles(std::vector<double> samples);
// The p-quantile of |sample - nominal|.
double deviationQuantile(const std::vector<double>& samples, double nominal, double q);

// stats.json's `haptics` section: servo period p50/p99/max (us), physics Hz, force-limit
// violations, stalls, errors, the deepest penetration and what real-time was granted.
json::Json toJson(const HapticStats& stats);
// {rating_n, commands, over_rating, steps_over_rating, max_n}, or null.
json::Json forceAuditJson(const std::optional<ForceAudit>& audit);
// One figure over repeated runs of a bench: {min, median, max, each} (the median by the
// one quantile rule); null for none.
json::Json spreadJson(const std::vector<double>& each);

// "haptics: 12000 servo ticks (period p99 1000.0 us), physics 1000 Hz (step p99 0.05 ms), ..."
std::string summaryLine(const HapticStats& stats);

}  // namespace imp::haptics
