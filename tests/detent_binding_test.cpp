// The `mode: detents` event binding: a knob's angle in degrees (what the interaction stage
// sends) to the signed detent counter the oven FMU reads, across the wrap of an endless knob.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "runtime/behavior/fmu_behavior.hpp"
#include "runtime/core/behavior_config.hpp"
#include "runtime/core/product/prototype.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp::behavior {
namespace {

Result<EventBinding> binding(const std::string& yaml) {
  auto node = config::parseYaml("fmu: " + std::string(IMP_BINARY_DIR) + "/fmus/oven.fmu\nevents:\n  timer_knob: " + yaml,
                                "test:behavior");
  EXPECT_TRUE(node) << node.error().message;
  auto cfg = parseBehaviorConfig(*node);
  if (!cfg) return std::unexpected(cfg.error());
  return cfg->events.at(0);
}

TEST(DetentBinding, ParsesAndNamesTheKeyOfABadValue) {
  auto b = binding("{variable: knob, mode: detents, per_detent_deg: 15, wrap_deg: 360}");
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(b->mode, EventMode::Detents);
  EXPECT_DOUBLE_EQ(b->perDetentDeg, 15);
  EXPECT_DOUBLE_EQ(b->wrapDeg, 360);
  auto missing = binding("{variable: knob, mode: detents}");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("events.timer_knob"), std::string::npos) << missing.error().message;
  EXPECT_NE(missing.error().message.find("per_detent_deg"), std::string::npos) << missing.error().message;
  auto zero = binding("{variable: knob, mode: detents, per_detent_deg: 0}");
  ASSERT_FALSE(zero);
  EXPECT_NE(zero.error().message.find("timer_knob.per_detent_deg: per_detent_deg must be within"), std::string::npos)
      << zero.error().message;
  auto wrap = binding("{variable: knob, mode: detents, per_detent_deg: 15, wrap_deg: 10}");
  ASSERT_FALSE(wrap);
  EXPECT_NE(wrap.error().message.find("timer_knob.wrap_deg"), std::string::npos) << wrap.error().message;
  auto stray = binding("{variable: knob, mode: set, per_detent_deg: 15}");
  ASSERT_FALSE(stray);
  EXPECT_NE(stray.error().message.find("per_detent_deg needs mode: detents"), std::string::npos) << stray.error().message;
}

TEST(DetentBinding, CountsDetentsBothWaysAndTakesTheShortWayRoundTheWrap) {
  EventBinding b;
  b.mode = EventMode::Detents;
  b.perDetentDeg = 15;
  b.wrapDeg = 360;
  DetentCounter endless(b);
  EXPECT_EQ(endless.delta(15), 1);
  EXPECT_EQ(endless.delta(30), 1);
  EXPECT_EQ(endless.delta(15), -1);
  EXPECT_EQ(endless.delta(0), -1);
  EXPECT_EQ(endless.delta(345), -1) << "0 -> 345 is one detent back, not 23 on";
  EXPECT_EQ(endless.delta(0), 1);
  EXPECT_EQ(endless.delta(60), 4) << "a jump of several detents (a coarse encoder event)";
  b.wrapDeg = 0;
  DetentCounter ranged(b);
  EXPECT_EQ(ranged.delta(345), 23) << "without a wrap the angle is what it says";
  b.perDetentDeg = 15.1;  // slightly off the encoder's 15: rounding the total keeps it from drifting
  DetentCounter off(b);
  double total = 0;
  for (int k = 1; k <= 60; ++k) total += off.delta(15.0 * k);
  EXPECT_EQ(total, 60) << "the whole angle decides: 900 deg / 15.1 rounds to 60";
  EXPECT_EQ(off.delta(NAN), 0) << "a broken angle turns nothing";
}

TEST(DetentBinding, AnEndlessKnobWithoutTheWrapIsRefusedNamingTheKey) {
  auto node = config::parseYaml(
      "controls:\n  knobs:\n    - {id: timer_knob, center: [0, 0, 0], axis: [0, 0, 1], radius: 0.02}\n"
      "behavior:\n  fmu: " + std::string(IMP_BINARY_DIR) + "/fmus/oven.fmu\n"
      "  events:\n    timer_knob: {variable: knob, mode: detents, per_detent_deg: 15}\n",
      "test:prototype");
  ASSERT_TRUE(node) << node.error().message;
  auto p = product::Prototype::parse(*node);
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("events.timer_knob.wrap_deg: knob 'timer_knob' is endless"), std::string::npos)
      << p.error().message;
}

// The oven prototype's binding into the FMU: 33 detents over a turn and a half set 5:30.
TEST(DetentBinding, TheOvenFmuCountsTheKnobsAnglesAsDetents) {
  auto node = config::loadYaml(std::string(IMP_TEST_CONFIG_DIR) + "/prototypes/oven.yaml");
  ASSERT_TRUE(node) << node.error().message;
  auto prototype = product::Prototype::parse(*node);
  ASSERT_TRUE(prototype) << prototype.error().message;
  auto created = FmuBehavior::create(*prototype->behavior);
  ASSERT_TRUE(created) << created.error().message;
  auto& model = **created;
  ASSERT_TRUE(model.start());
  for (int k = 1; k <= 35; ++k) ASSERT_TRUE(model.send("timer_knob", std::fmod(15.0 * k, 360.0)));
  for (int k = 34; k >= 33; --k) ASSERT_TRUE(model.send("timer_knob", std::fmod(15.0 * k, 360.0)));  // overshoot, back
  const int timer = *model.stateIndex("timer"), mode = *model.stateIndex("mode");
  StateSnapshot s;
  for (int i = 0; i < 200 && (!model.latest(s) || s.values.at(timer) != 330); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(s.values.at(timer), 330) << "33 detents of 10 s";
  EXPECT_EQ(s.values.at(mode), 1) << "setting";
  model.stop();
}

}  // namespace
}  // namespace imp::behavior
