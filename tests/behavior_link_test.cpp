// The Behavior interface over the FMU host in real time, its config mapping, and the two
// thread-crossing primitives it rests on (never a torn state, never a silently lost event).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "runtime/core/behavior_config.hpp"
#include "runtime/behavior/create_behavior.hpp"
#include "runtime/behavior/fmu_behavior.hpp"
#include "runtime/core/spsc_queue.hpp"
#include "runtime/core/triple_buffer.hpp"
#include "tests/behavior_test_util.hpp"
#include "tests/test_config.hpp"

namespace {

using namespace imp::behavior;
using imp::SpscQueue;
using imp::TripleBuffer;

imp::Result<BehaviorConfig> configFromText(const std::string& yaml) {
  auto node = imp::config::parseYaml(yaml, "test:behavior.yaml");
  if (!node) return std::unexpected(node.error());
  return parseBehaviorConfig(**node->at("behavior"));
}

std::string mixerSection(const std::string& extra = "") {
  return "behavior:\n  fmu: " + imp::test::hotMixerFmu() + "\n  step: 0.005\n" + extra;
}

// Polls the latest state until `pred` holds or `timeout` passes, as a frame loop would.
template <class Pred>
bool waitFor(Behavior& b, StateSnapshot& s, Pred pred, std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (b.latest(s) && pred(s)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

TEST(BehaviorConfig, DefaultPrototypeMapsEveryControlAndOutput) {
  const auto config = imp::test::loadDefaultConfig();
  auto section = config.atPath({"prototype", "behavior"});
  ASSERT_TRUE(section) << section.error().message;
  auto cfg = parseBehaviorConfig(**section);
  ASSERT_TRUE(cfg) << cfg.error().message;
  EXPECT_EQ(cfg->kind, "fmu");
  EXPECT_NE(cfg->fmuPath.find("hot_mixer.fmu"), std::string::npos);
  EXPECT_EQ(cfg->events.size(), 16u);
  auto b = createBehavior(*cfg);  // as the composition root does
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_TRUE((*b)->eventId("power"));
  EXPECT_TRUE((*b)->eventId("speed"));
  EXPECT_TRUE((*b)->stateIndex("led[8]"));
  EXPECT_TRUE((*b)->stateIndex("OR"));
  EXPECT_EQ((*b)->health().state, HealthState::Stopped) << "created, not started";
}

TEST(BehaviorConfig, BadMappingsNameTheKeyAndTheVariable) {
  auto cfg = configFromText(mixerSection("  events:\n    power: powr\n"));
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto b = FmuBehavior::create(*cfg);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("test:behavior.yaml:5: behavior.events.power"), std::string::npos)
      << b.error().message;
  EXPECT_NE(b.error().message.find("has no variable 'powr'"), std::string::npos) << b.error().message;

  auto out = configFromText(mixerSection("  events:\n    press: mode\n"));
  ASSERT_TRUE(out);
  auto b2 = FmuBehavior::create(*out);
  ASSERT_FALSE(b2);
  EXPECT_NE(b2.error().message.find("'mode'"), std::string::npos) << b2.error().message;
  EXPECT_NE(b2.error().message.find("not an input"), std::string::npos) << b2.error().message;

  auto typo = configFromText(mixerSection("  stepsize: 0.1\n"));
  ASSERT_FALSE(typo);
  EXPECT_NE(typo.error().message.find("stepsize"), std::string::npos) << typo.error().message;

  auto missing = configFromText("behavior:\n  fmu: no_such_model.fmu\n");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("behavior.fmu: FMU 'no_such_model.fmu' not found"), std::string::npos)
      << missing.error().message;
}

TEST(FmuBehavior, PowerEventReachesTestThenOnInRealTime) {
  auto cfg = configFromText(mixerSection("  events:\n    power: power\n    speed: {variable: knob_angle, mode: set}\n"
                                         "  states:\n    mode: mode\n    speed: VEL_desired\n"));
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto created = FmuBehavior::create(*cfg);
  ASSERT_TRUE(created) << created.error().message;
  FmuBehavior& b = **created;
  ASSERT_TRUE(b.start());
  EXPECT_EQ(b.health().state, HealthState::Running);
  StateSnapshot s;
  ASSERT_TRUE(waitFor(b, s, [](const StateSnapshot& x) { return x.step > 0; }));
  const int mode = *b.stateIndex("mode");
  EXPECT_EQ(s.values[mode], 0.0);

  auto seq = b.send("power");
  ASSERT_TRUE(seq) << seq.error().message;
  ASSERT_TRUE(waitFor(b, s, [&](const StateSnapshot& x) { return x.lastEventSeq >= *seq; }));
  EXPECT_EQ(s.values[mode], 1.0) << "the step that applied the event already shows TEST";
  ASSERT_TRUE(waitFor(b, s, [&](const StateSnapshot& x) { return x.values[mode] == 2.0; }));
  EXPECT_GE(s.simTime, 1.5);

  ASSERT_TRUE(b.send("speed", 120.0));
  ASSERT_TRUE(waitFor(b, s, [&](const StateSnapshot& x) { return x.values[*b.stateIndex("speed")] == 1000.0; }));
  const auto st = b.stats();
  EXPECT_EQ(st.eventsSent, 2u);
  EXPECT_EQ(st.eventsDelivered, 2u);
  EXPECT_EQ(st.eventsLost, 0u);
  EXPECT_FALSE(b.send("nope"));
  b.stop();
  EXPECT_EQ(b.health().state, HealthState::Stopped);
}

TEST(FmuBehavior, AFullQueueIsReportedAndCountedNeverSilent) {
  auto cfg = configFromText(mixerSection("  events:\n    power: power\n"));
  ASSERT_TRUE(cfg);
  auto b = FmuBehavior::create(*cfg);
  ASSERT_TRUE(b) << b.error().message;
  for (std::size_t k = 0; k < FmuBehavior::kQueueCapacity; ++k) ASSERT_TRUE((*b)->send("power")) << k;
  auto overflow = (*b)->send("power");  // not started: nobody drains the queue
  ASSERT_FALSE(overflow);
  EXPECT_NE(overflow.error().message.find("queue full"), std::string::npos);
  EXPECT_EQ((*b)->stats().eventsLost, 1u);
}

TEST(TripleBuffer, TheReaderNeverSeesATornValue) {
  TripleBuffer<std::vector<long>> buf;
  buf.reset(std::vector<long>(64, 0));
  std::atomic<bool> done{false};
  std::atomic<long> reads{0};
  long lastPublished = 0;
  // The writer goes on until the reader has read at least once: on a loaded machine the
  // reader thread may otherwise not run before 200000 values are through.
  std::thread writer([&] {
    for (long k = 1; k <= 200000 || reads.load() == 0; ++k) {
      auto& v = buf.back();
      for (auto& x : v) x = k;
      buf.publish();
      lastPublished = k;
    }
    done = true;
  });
  long last = 0, torn = 0;
  while (!done.load()) {
    if (!buf.refresh()) continue;
    const auto& v = buf.front();
    for (long x : v) torn += x != v[0];
    EXPECT_GE(v[0], last) << "values only move forward";
    last = v[0];
    ++reads;
  }
  writer.join();
  buf.refresh();
  EXPECT_EQ(buf.front()[0], lastPublished);
  EXPECT_GE(lastPublished, 200000);
  EXPECT_EQ(torn, 0);
  EXPECT_GT(reads.load(), 0);
}

TEST(SpscQueue, EveryEventArrivesInOrder) {
  SpscQueue<std::uint64_t> q(256);
  constexpr std::uint64_t kCount = 200000;
  std::thread producer([&] {
    for (std::uint64_t k = 1; k <= kCount;)
      if (q.tryPush(k)) ++k;
  });
  std::uint64_t expect = 1, v = 0;
  while (expect <= kCount)
    if (q.tryPop(v)) {
      ASSERT_EQ(v, expect);
      ++expect;
    }
  producer.join();
  EXPECT_FALSE(q.tryPop(v));
}

}  // namespace

namespace {

TEST(FmuBehavior, AnFmuErrorMarksTheBehaviourFailedAndTheCallerGoesOn) {
  const std::string fmu = std::string(IMP_BINARY_DIR) + "/fmus/faulty.fmu";
  auto cfg = configFromText("behavior:\n  fmu: " + fmu + "\n  step: 0.01\n  events:\n    poke: poke\n");
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto created = FmuBehavior::create(*cfg);
  ASSERT_TRUE(created) << created.error().message;
  FmuBehavior& b = **created;
  ASSERT_TRUE(b.start());
  ASSERT_TRUE(b.send("poke"));
  StateSnapshot s;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (b.health().state == HealthState::Running && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const Health h = b.health();
  ASSERT_EQ(h.state, HealthState::Failed);
  EXPECT_NE(h.reason.find("faulty.fmu: fmi2DoStep(t=0.05"), std::string::npos) << h.reason;
  EXPECT_NE(h.reason.find("returned fmi2Error: simulated fault at t=0.050"), std::string::npos) << h.reason;
  EXPECT_TRUE(b.latest(s)) << "the last good state stays readable";
  EXPECT_EQ(s.values[*b.stateIndex("count")], 1.0);
  auto after = b.send("poke");
  ASSERT_FALSE(after);
  EXPECT_NE(after.error().message.find("behaviour failed"), std::string::npos);
  b.stop();
  EXPECT_EQ(b.health().state, HealthState::Failed) << "stop() keeps the failure visible";
}

}  // namespace

namespace {

TEST(FmuBehavior, ALateStepperCatchesUpWithinTheLimitThenDropsTheBacklog) {
  const std::string fmu = std::string(IMP_BINARY_DIR) + "/fmus/faulty.fmu";
  auto cfg = configFromText("behavior:\n  fmu: " + fmu + "\n  step: 0.01\n  catch_up_steps: 2\n  events:\n"
                            "    delay: {variable: step_delay, mode: set}\n    fail: {variable: fail_time, mode: set}\n");
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto created = FmuBehavior::create(*cfg);
  ASSERT_TRUE(created) << created.error().message;
  FmuBehavior& b = **created;
  ASSERT_TRUE(b.send("fail", 1e9));    // never fail here
  ASSERT_TRUE(b.send("delay", 0.03));  // each step takes three steps of real time
  ASSERT_TRUE(b.start());
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  const auto st = b.stats();
  EXPECT_EQ(b.health().state, HealthState::Running);
  EXPECT_GT(st.stepsSkipped, 0u) << "beyond the catch-up limit real time is dropped, counted";
  EXPECT_LT(st.steps, 30u) << "not racing to make up every lost step";
  StateSnapshot s;
  ASSERT_TRUE(b.latest(s));
  EXPECT_NEAR(s.simTime, 0.01 * static_cast<double>(s.step), 1e-9) << "model time advances by whole steps only";
  b.stop();
}

}  // namespace
