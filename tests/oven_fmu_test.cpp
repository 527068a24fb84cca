// The oven FMU through the FMI host: the cooking tasks of the ch. 5 usability test end to end.
#include <gtest/gtest.h>

#include "tests/behavior_test_util.hpp"

namespace {

using imp::test::FmuRig;
using imp::test::ovenFmu;

enum Mode { Idle = 0, Setting = 1, Cooking = 2, Paused = 3, Done = 4 };

std::string lcd(FmuRig& o) {
  std::string s;
  for (const char* d : {"md", "mu", "sd", "su"}) {
    const int v = o.geti(d);
    s += v < 0 ? ' ' : static_cast<char>('0' + v);
    if (std::string(d) == "mu") s += o.geti("colon") ? ':' : ' ';
  }
  return s;
}

TEST(OvenFmu, ReheatAtSixHundredWattsForNinetySecondsWithTheDoorOpenedHalfway) {
  FmuRig o(ovenFmu());
  ASSERT_TRUE(o.ok());
  o.step();
  EXPECT_EQ(o.geti("mode"), Idle);
  EXPECT_EQ(lcd(o), "12:00") << "the clock while idle";
  o.press("microwave");
  EXPECT_EQ(o.geti("mode"), Setting);
  EXPECT_EQ(o.geti("lcd_power"), 800);
  EXPECT_EQ(o.geti("icon_micro"), 1);
  o.press("power_down");
  EXPECT_EQ(o.geti("lcd_power"), 600);
  o.press("knob", 9);  // nine detents of 10 s
  EXPECT_EQ(lcd(o), "01:30");
  o.press("start");
  EXPECT_EQ(o.geti("mode"), Cooking);
  EXPECT_EQ(o.geti("turntable"), 1);
  EXPECT_EQ(o.geti("lamp"), 1);
  o.run(45.0);
  EXPECT_EQ(o.geti("timer"), 45);
  EXPECT_EQ(lcd(o), "00:45");
  o.press("door");
  EXPECT_EQ(o.geti("mode"), Paused) << "opening the door pauses";
  EXPECT_EQ(o.geti("door_open"), 1);
  o.run(5.0);
  EXPECT_EQ(o.geti("timer"), 45) << "the timer holds while paused";
  o.press("start");
  EXPECT_EQ(o.geti("mode"), Paused) << "no start with the door open";
  o.press("door");
  o.press("start");
  EXPECT_EQ(o.geti("mode"), Cooking);
  o.run(45.5);
  EXPECT_EQ(o.geti("mode"), Done);
  EXPECT_EQ(o.geti("timer"), 0);
  EXPECT_EQ(o.geti("beep"), 3);
  EXPECT_EQ(o.geti("turntable"), 0);
  o.press("door");
  EXPECT_EQ(o.geti("mode"), Idle);
}

TEST(OvenFmu, BakeWithConvectionAtTwoHundredDegreesForTwoMinutes) {
  FmuRig o(ovenFmu());
  ASSERT_TRUE(o.ok());
  o.press("convection");
  EXPECT_EQ(o.geti("lcd_temp"), 180);
  EXPECT_EQ(o.geti("icon_fan"), 1);
  o.press("power_up");  // no microwave power for convection
  EXPECT_EQ(o.geti("lcd_power"), 0);
  o.press("temp_up", 2);
  EXPECT_EQ(o.geti("lcd_temp"), 200);
  o.press("knob", 12);
  EXPECT_EQ(lcd(o), "02:00");
  o.press("start");
  o.run(100.0);
  EXPECT_NEAR(o.get("cavity_temperature"), 200.0, 1e-9) << "2 degC/s from 20 degC reaches 200 in 90 s";
  o.run(21.0);
  EXPECT_EQ(o.geti("mode"), Done);
  EXPECT_LT(o.get("cavity_temperature"), 200.0) << "cools once done";
}

TEST(OvenFmu, KnobStepsAndTheNinetyMinuteCap) {
  FmuRig o(ovenFmu());
  ASSERT_TRUE(o.ok());
  o.press("knob", 60);
  EXPECT_EQ(o.geti("timer"), 600);
  o.press("knob");
  EXPECT_EQ(o.geti("timer"), 630);
  o.press("knob", 39);
  EXPECT_EQ(o.geti("timer"), 1800);
  o.press("knob");
  EXPECT_EQ(o.geti("timer"), 1860);
  o.press("knob", 100);
  EXPECT_EQ(o.geti("timer"), 5400) << "capped at 90 min";
  EXPECT_EQ(lcd(o), "90:00");
  o.press("knob", -1);
  EXPECT_EQ(o.geti("timer"), 5340);
  o.press("knob", -200);
  EXPECT_EQ(o.geti("timer"), 0);
}

TEST(OvenFmu, ExpressStartStopAndClear) {
  FmuRig o(ovenFmu());
  ASSERT_TRUE(o.ok());
  o.press("start");
  EXPECT_EQ(o.geti("mode"), Cooking);
  EXPECT_EQ(o.geti("lcd_power"), 1000);
  EXPECT_EQ(o.geti("timer"), 30);
  o.press("start");
  EXPECT_EQ(o.geti("timer"), 60) << "+30 s while cooking";
  o.press("stop");
  EXPECT_EQ(o.geti("mode"), Paused);
  o.press("stop");
  EXPECT_EQ(o.geti("mode"), Idle);
  EXPECT_EQ(o.geti("timer"), 0);
  o.press("light");
  EXPECT_EQ(o.geti("lamp"), 1);
  o.press("clock");
  EXPECT_EQ(lcd(o), "     ") << "the clock hidden";
}

}  // namespace
