#include "runtime/haptics/haptic_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "runtime/core/sample_series.hpp"

namespace imp::haptics {

namespace {

json::Json number(double x) { return json::significant(x, 4); }

}  // namespace

json::Json forceAuditJson(const std::optional<ForceAudit>& a) {
  if (!a) return nullptr;
  return {{"rating_n", number(a->ratingN)}, {"commands", a->commands}, {"over_rating", a->overRating},
          {"steps_over_rating", a->stepsOverRating}, {"max_n", number(a->maxN)}};
}

Quantiles quantiles(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  return {quantileOfSorted(v, 0.5), quantileOfSorted(v, 0.99), quantileOfSorted(v, 0.999), v.back()};
}

double deviationQuantile(const std::vector<double>& samples, double nominal, double q) {
  if (samples.empty()) return 0;
  std::vector<double> d;
  d.reserve(samples.size());
  for (double s : samples) d.push_back(std::abs(s - nominal));
  return quantile(std::move(d), q);
}

json::Json toJson(const HapticStats& s) {
  const Quantiles period = quantiles(s.servoPeriodUs), step = quantiles(s.physicsStepMs);
  json::Json j = {{"time", s.simulatedTime ? "simulated (lockstep)" : "monotonic"},
                  {"servo_hz", number(s.servoHz)},
                  {"servo_ticks", s.servoTicks}};
  j["servo_period_us"] = {{"p50", number(period.p50)}, {"p99", number(period.p99)}, {"max", number(period.max)}};
  j["physics_hz"] = number(s.physicsMeasuredHz);
  j["physics_steps"] = s.physicsSteps;
  j["physics_step_ms"] = {{"p50", number(step.p50)}, {"p99", number(step.p99)}, {"max", number(step.max)}};
  j["force_limit_violations"] = s.forceAudit ? json::Json(s.forceAudit->overRating) : json::Json(nullptr);
  j["force_audit"] = forceAuditJson(s.forceAudit);
  j["saturated_ticks"] = s.saturatedTicks;
  j["stalls"] = {{"servo", s.servoStalls}, {"physics", s.physicsStalls}};
  j["device_errors"] = {{"read", s.readErrors}, {"command", s.commandErrors}};
  j["max_penetration_mm"] = number(s.maxPenetrationMm);
  j["max_penetration_into_objects_mm"] = number(s.maxObjectPenetrationMm);
  j["realtime"] = {{"requested", s.realtime.requested}, {"sched_fifo", s.realtime.scheduling},
                   {"memory_locked", s.realtime.memoryLocked}};
  if (!s.realtime.detail.empty()) j["realtime"]["detail"] = s.realtime.detail;
  return j;
}

json::Json spreadJson(const std::vector<double>& each) {
  if (each.empty()) return nullptr;
  json::Json all = json::Json::array();
  for (double x : each) all.push_back(number(x));
  const Quantiles q = quantiles(each);
  return {{"min", number(*std::min_element(each.begin(), each.end()))}, {"median", number(q.p50)},
          {"max", number(q.max)}, {"each", all}};
}

std::string summaryLine(const HapticStats& s) {
  char line[320];
  std::snprintf(line, sizeof line,
                "haptics: %llu servo ticks (period p99 %.1f us%s), physics %.0f Hz (step p99 %.3f ms), %s force-limit "
                "violations, %llu stalls, deepest penetration %.2f mm",
                static_cast<unsigned long long>(s.servoTicks), quantiles(s.servoPeriodUs).p99,
                s.simulatedTime ? ", simulated time" : "", s.physicsMeasuredHz, quantiles(s.physicsStepMs).p99,
                s.forceAudit ? std::to_string(s.forceAudit->overRating).c_str() : "unaudited",
                static_cast<unsigned long long>(s.servoStalls + s.physicsStalls), s.maxPenetrationMm);
  return line;
}

}  // namespace imp::haptics
