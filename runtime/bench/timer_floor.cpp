#include "runtime/bench/timer_floor.hpp"

#include "runtime/haptics/haptic_stats.hpp"

namespace imp::bench {
namespace {

using json::Json;

std::vector<double> pooled(const std::vector<std::vector<double>>& phases) {
  std::vector<double> all;
  for (const auto& p : phases) all.insert(all.end(), p.begin(), p.end());
  return all;
}

std::vector<double> jitterOfEach(const std::vector<std::vector<double>>& phases, double nominalUs) {
  std::vector<double> each;
  for (const auto& p : phases)
    if (!p.empty()) each.push_back(haptics::deviationQuantile(p, nominalUs, 0.999));
  return each;
}

Json distributionJson(const std::vector<std::vector<double>>& phases, double nominalUs) {
  auto n = [](double x) { return json::significant(x, 4); };
  const haptics::Quantiles q = haptics::quantiles(pooled(phases));
  return {{"period_us", {{"p50", n(q.p50)}, {"p99", n(q.p99)}, {"p999", n(q.p999)}, {"max", n(q.max)}}},
          {"jitter_us_p999", haptics::spreadJson(jitterOfEach(phases, nominalUs))}};
}

}  // namespace

Result<TimerFloorPhases> alternateFloorPhases(int phases, const FloorPhaseRunners& run) {
  TimerFloorPhases out;
  for (int i = 0; i < phases; ++i) {
    if (auto s = run.probe(out); !s) return std::unexpected(s.error());
    if (auto s = run.servo(out); !s) return std::unexpected(s.error());
  }
  return out;
}

Json timerFloorJson(const TimerFloorPhases& phases, double nominalUs) {
  const std::vector<double> floorEach = jitterOfEach(phases.probeUs, nominalUs),
                            servoEach = jitterOfEach(phases.servoUs, nominalUs);
  if (floorEach.empty()) return nullptr;  // no probe phase measured a period
  const double floor = haptics::quantiles(floorEach).p50;
  const double servo = servoEach.empty() ? 0 : haptics::quantiles(servoEach).p50;
  Json j = {{"phases", phases.probeUs.size()},
            {"order", "alternating, the bare timer first; never both at once"},
            {"probe_alone", distributionJson(phases.probeUs, nominalUs)},
            {"servo_alone", distributionJson(phases.servoUs, nominalUs)},
            {"rt_scheduling", phases.realtime},
            {"servo_jitter_over_floor",
             floor > 0 && !servoEach.empty() ? json::significant(servo / floor, 4) : Json(nullptr)}};
  if (!phases.detail.empty()) j["rt_detail"] = phases.detail;
  return j;
}

}  // namespace imp::bench
