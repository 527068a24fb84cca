// The timer floor of `imp bench haptics` (runtime/bench/timer_floor): its phases alternate and
// never overlap, and a servo whose own ticks run late is reported above a floor that is not.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "runtime/bench/timer_floor.hpp"

namespace imp::bench {
namespace {

// 1 kHz periods that wander by up to `spreadUs`, with one of `lateUs` every `lateEvery`.
std::vector<double> periods(int count, double spreadUs, int lateEvery = 0, double lateUs = 0) {
  std::vector<double> p;
  for (int i = 0; i < count; ++i) {
    const bool late = lateEvery > 0 && i % lateEvery == lateEvery - 1;
    p.push_back(late ? lateUs : 1000 + spreadUs * ((i % 7) - 3) / 3.0);
  }
  return p;
}

TEST(TimerFloor, PhasesAlternateTheBareTimerFirst) {
  std::string order;
  FloorPhaseRunners run;
  run.probe = [&](TimerFloorPhases& into) -> Status {
    order += 'p';
    into.probeUs.push_back(periods(100, 5));
    return {};
  };
  run.servo = [&](TimerFloorPhases& into) -> Status {
    order += 's';
    into.servoUs.push_back(periods(100, 5));
    return {};
  };
  auto phases = alternateFloorPhases(3, run);
  ASSERT_TRUE(phases) << phases.error().message;
  EXPECT_EQ(order, "pspsps");
  EXPECT_EQ(phases->probeUs.size(), 3u);
  EXPECT_EQ(phases->servoUs.size(), 3u);
}

TEST(TimerFloor, AFailedPhaseEndsTheAlternation) {
  int servoPhases = 0;
  FloorPhaseRunners run;
  run.probe = [](TimerFloorPhases&) -> Status { return fail(ErrorCode::Io, "no camera frame"); };
  run.servo = [&](TimerFloorPhases&) -> Status { ++servoPhases; return {}; };
  auto phases = alternateFloorPhases(3, run);
  ASSERT_FALSE(phases);
  EXPECT_EQ(phases.error().message, "no camera frame");
  EXPECT_EQ(servoPhases, 0);
}

TEST(TimerFloor, AServoWhoseTicksRunLateStandsAboveTheFloor) {
  TimerFloorPhases late, own;
  for (int i = 0; i < 3; ++i) {
    late.probeUs.push_back(periods(5000, 6));
    late.servoUs.push_back(periods(5000, 6, 100, 3000));  // every 100th tick 2 ms late
    own.probeUs.push_back(periods(5000, 6));
    own.servoUs.push_back(periods(5000, 6));
  }
  const json::Json lateJ = timerFloorJson(late, 1000), ownJ = timerFloorJson(own, 1000);
  EXPECT_GT(lateJ["servo_jitter_over_floor"].get<double>(), 100) << json::formatJson(lateJ);
  EXPECT_NEAR(ownJ["servo_jitter_over_floor"].get<double>(), 1.0, 0.01) << json::formatJson(ownJ);
  EXPECT_NEAR(lateJ["servo_alone"]["jitter_us_p999"]["median"].get<double>(), 2000, 1);
  EXPECT_NEAR(lateJ["probe_alone"]["jitter_us_p999"]["median"].get<double>(), 6, 0.01);
  EXPECT_EQ(lateJ["probe_alone"]["jitter_us_p999"]["each"].size(), 3u);
  EXPECT_EQ(lateJ["servo_alone"]["period_us"]["max"].get<double>(), 3000);
}

TEST(TimerFloor, NothingMeasuredIsNullNotZero) {
  TimerFloorPhases none;
  none.probeUs.assign(3, {});
  none.servoUs.push_back(periods(100, 5));
  EXPECT_TRUE(timerFloorJson(none, 1000).is_null());
  TimerFloorPhases noServo;
  noServo.probeUs.push_back(periods(100, 5));
  EXPECT_TRUE(timerFloorJson(noServo, 1000)["servo_jitter_over_floor"].is_null());
}

}  // namespace
}  // namespace imp::bench
