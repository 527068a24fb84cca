// The hot-mixer FMU through the FMI host: the behaviour of dissertation 4.3.1, Fig. 4.10-4.11.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/behavior_test_util.hpp"

namespace {

using imp::test::MixerRig;

TEST(HotMixerFmu, PowerGoesOffTestOnAndBackOff) {
  MixerRig m;
  ASSERT_TRUE(m.ok());
  m.step();
  EXPECT_EQ(m.geti("mode"), 0);
  EXPECT_EQ(m.geti("off_state"), 0);  // cold_off
  EXPECT_EQ(m.geti("md"), -1);        // blank display
  m.press("power");
  EXPECT_EQ(m.geti("mode"), 1);
  for (int k = 1; k <= 8; ++k) EXPECT_EQ(m.geti("led[" + std::to_string(k) + "]"), 1) << k;
  for (const char* d : {"md", "mu", "sd", "su"}) EXPECT_EQ(m.geti(d), 8) << d;
  for (const char* i : {"colon", "icon_timer", "icon_weigh", "icon_knead", "icon_reverse"}) EXPECT_EQ(m.geti(i), 1) << i;
  m.press("timer_plus");  // the panel is dead during the test
  m.run(1.0);
  EXPECT_EQ(m.geti("mode"), 1);
  m.run(0.6);
  EXPECT_EQ(m.geti("mode"), 2);
  EXPECT_EQ(m.geti("timer"), 0);
  EXPECT_EQ(m.geti("md"), 0);
  EXPECT_EQ(m.geti("led[1]"), 0);
  m.press("power");
  EXPECT_EQ(m.geti("mode"), 0);
  EXPECT_EQ(m.geti("su"), -1);
}

TEST(HotMixerFmu, TimerIncrementRulesAndSixtyMinuteCap) {
  MixerRig m;
  ASSERT_TRUE(m.ok());
  m.powerOn();
  std::vector<int> seen{0};
  for (int k = 0; k < 140 && seen.back() < 3600; ++k) {
    m.press("timer_plus");
    seen.push_back(m.geti("timer"));
  }
  ASSERT_EQ(seen.back(), 3600);
  for (std::size_t k = 1; k < seen.size(); ++k) {
    const int before = seen[k - 1], inc = seen[k] - before;
    const int want = before < 60 ? 1 : (before < 600 ? 30 : 60);
    EXPECT_EQ(inc, want) << "from " << before << " s";
  }
  EXPECT_EQ(seen.size() - 1, 60u + 18u + 50u);  // 0->60 by 1 s, 60->600 by 30 s, 600->3600 by 60 s
  m.press("timer_plus");
  EXPECT_EQ(m.geti("timer"), 3600) << "capped at 60 min";
  EXPECT_EQ(m.geti("md"), 6);
  EXPECT_EQ(m.geti("mu"), 0);
  EXPECT_EQ(m.geti("sd"), 0);
  EXPECT_EQ(m.geti("su"), 0);
  EXPECT_EQ(m.geti("icon_timer"), 1);
  m.press("timer_minus");
  EXPECT_EQ(m.geti("timer"), 3540);
  m.press("timer_minus", 49);  // down to 600 by minutes
  EXPECT_EQ(m.geti("timer"), 600);
  m.press("timer_minus");
  EXPECT_EQ(m.geti("timer"), 570);
  m.press("timer_minus", 17);
  EXPECT_EQ(m.geti("timer"), 60);
  m.press("timer_minus");
  EXPECT_EQ(m.geti("timer"), 59);
  EXPECT_EQ(m.geti("mu"), 0);
  EXPECT_EQ(m.geti("sd"), 5);
  EXPECT_EQ(m.geti("su"), 9);
  m.press("timer_minus", 100);
  EXPECT_EQ(m.geti("timer"), 0) << "floor at 0";
}

TEST(HotMixerFmu, TwoPressesInOneStepBothCount) {
  MixerRig m;
  ASSERT_TRUE(m.ok());
  m.powerOn();
  m.press("timer_plus", 2);
  EXPECT_EQ(m.geti("timer"), 2);
}

TEST(HotMixerFmu, TemperatureNeedsATimerAndLedsLightInOrder) {
  MixerRig m;
  ASSERT_TRUE(m.ok());
  m.powerOn();
  m.press("temp_70");
  EXPECT_EQ(m.get("target_temperature"), 0.0) << "no timer: the temperature cannot be set";
  EXPECT_EQ(m.geti("led[5]"), 0);
  m.press("timer_plus", 68);  // 5 min
  ASSERT_EQ(m.geti("timer"), 300);
  m.press("temp_70");
  EXPECT_EQ(m.get("target_temperature"), 70.0);
  EXPECT_EQ(m.geti("led[5]"), 2) << "the chosen temperature's LED flashes";
  std::vector<int> order;  // LED indices in the order they come on
  std::vector<bool> lit(9, false);
  for (int k = 0; k < 6000 && m.geti("led[5]") != 1; ++k) {
    m.step();
    for (int i = 1; i <= 8; ++i)
      if (!lit[i] && m.geti("led[" + std::to_string(i) + "]") == 1) {
        lit[i] = true;
        order.push_back(i);
      }
  }
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_NEAR(m.get("temperature"), 70.0, 1e-9);
  for (int i = 6; i <= 8; ++i) EXPECT_EQ(m.geti("led[" + std::to_string(i) + "]"), 0) << i;
  EXPECT_LT(m.geti("timer"), 300) << "the timer runs while heating";
}

TEST(HotMixerFmu, KnobAngleMapsThroughTheSpeedTable) {
  MixerRig m;
  ASSERT_TRUE(m.ok());
  m.powerOn();
  const double ors[] = {0, 30, 60, 90, 120, 150, 180, 210, 240, 270, 300};
  const double vels[] = {0, 100, 250, 500, 1000, 1500, 2000, 3000, 4000, 5000, 6000};
  for (int k = 0; k < 11; ++k) {
    m.set("knob_angle", ors[k] + (k % 2 == 0 ? 9.0 : -9.0));  // off-detent angles snap to the nearest
    m.step();
    EXPECT_EQ(m.get("OR"), ors[k]) << k;
    EXPECT_EQ(m.get("VEL_desired"), vels[k]) << k;
  }
  m.run(2.0);
  EXPECT_NEAR(m.get("motor_speed"), 6000.0, 6000.0 * 0.01) << "the PID motor tracks VEL_desired";
  m.press("turbo");
  EXPECT_EQ(m.get("VEL_desired"), 10200.0);
  EXPECT_EQ(m.geti("icon_turbo"), 1);
  m.press("turbo");
  m.press("reverse");
  EXPECT_EQ(m.get("VEL_desired"), -6000.0);
  EXPECT_EQ(m.geti("icon_reverse"), 1);
}

TEST(HotMixerFmu, TheJobEndsWhenTheTimerRunsOut) {
  MixerRig m;
  ASSERT_TRUE(m.ok());
  m.powerOn();
  m.press("timer_plus", 3);
  m.set("knob_angle", 90);
  m.step();
  EXPECT_EQ(m.get("VEL_desired"), 500.0);
  m.run(3.05);
  EXPECT_EQ(m.geti("timer"), 0);
  EXPECT_EQ(m.geti("job_done"), 1);
  EXPECT_EQ(m.get("VEL_desired"), 0.0);
  m.run(2.0);
  EXPECT_NEAR(m.get("motor_speed"), 0.0, 5.0);
  m.set("knob_angle", 0);  // back to 0 re-arms the motor
  m.step();
  m.set("knob_angle", 60);
  m.step();
  EXPECT_EQ(m.get("VEL_desired"), 250.0);
}

TEST(HotMixerFmu, HotDissipateAfterSwitchingOffHot) {
  imp::behavior::FmuOptions options;
  options.initialValues = {{"heat_rate", 20.0}, {"cool_rate", 5.0}};
  MixerRig m(options);
  ASSERT_TRUE(m.ok());
  m.powerOn();
  m.press("timer_plus", 70);
  m.press("temp_50");
  m.run(3.0);
  EXPECT_NEAR(m.get("temperature"), 50.0, 1e-9);
  m.press("power");
  EXPECT_EQ(m.geti("mode"), 0);
  EXPECT_EQ(m.geti("off_state"), 1) << "hot_dissipate";
  EXPECT_EQ(m.geti("led[2]"), 1) << "the levels still reached stay lit while dissipating";
  m.run(4.0);
  EXPECT_EQ(m.geti("off_state"), 0) << "cold_off once below 37 degC";
  EXPECT_EQ(m.geti("led[1]"), 0);
}

}  // namespace
