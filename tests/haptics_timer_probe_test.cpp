// The timer floor of `imp bench haptics`: a bare thread that only sleeps to its 1 kHz
// deadlines measures one period per wake-up, about 1 ms each, keeps no more than it was
// given room for, and says why it runs without SCHED_FIFO when that is not asked for.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "runtime/haptics/haptic_stats.hpp"
#include "runtime/haptics/timer_probe.hpp"

namespace imp::haptics {
namespace {

TEST(TimerProbe, MeasuresOnePeriodPerWakeUpAtTheRateAsked) {
  TimerProbe probe;
  RealtimeSettings best;
  best.enabled = false;  // the test must not depend on the machine granting SCHED_FIFO
  probe.start(1000, best, 100000);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const TimerProbeResult r = probe.stop();
  EXPECT_FALSE(r.realtime);
  EXPECT_NE(r.detail.find("enabled is false"), std::string::npos) << r.detail;
  // 300 ms at 1 kHz: a slow, shared machine skips deadlines, but never makes more of them.
  EXPECT_GT(r.periodsUs.size(), 30u);
  EXPECT_LE(r.periodsUs.size(), 310u);
  // On the grid of deadlines: a late wake-up is followed by a short period, so the
  // periods add up to the time between the first and the last wake-up, and most are 1 ms.
  double total = 0;
  for (double p : r.periodsUs) total += p;
  const double mean = total / static_cast<double>(r.periodsUs.size());
  EXPECT_GE(mean, 950.0) << "no wake-up before its deadline";
  EXPECT_LE(mean, 10000.0);
  EXPECT_NEAR(quantiles(r.periodsUs).p50, 1000.0, 250.0);
  EXPECT_TRUE(probe.stop().periodsUs.empty()) << "a second stop has nothing more";
}

TEST(TimerProbe, KeepsNoMoreThanItsRoom) {
  TimerProbe probe;
  RealtimeSettings best;
  best.enabled = false;
  probe.start(2000, best, 10);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(probe.stop().periodsUs.size(), 10u);
}

}  // namespace
}  // namespace imp::haptics
