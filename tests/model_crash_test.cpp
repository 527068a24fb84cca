// A behaviour model that crashes or fails inside fmi2DoStep (issue 17's fault matrix): the
// guard turns the crash into a failed behaviour with the signal named, the process goes on,
// and later presses are refused - counted, never silently lost.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>

#include "runtime/behavior/fmu_behavior.hpp"
#include "runtime/behavior/model_call_guard.hpp"
#include "runtime/core/behavior_config.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "tests/behavior_test_util.hpp"

#if defined(__SANITIZE_THREAD__)
#define IMP_UNDER_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define IMP_UNDER_TSAN 1
#endif
#endif

namespace imp::behavior {
namespace {

TEST(ModelCallGuard, ACrashInsideTheCallIsReturnedAndTheThreadGoesOn) {
#ifdef IMP_UNDER_TSAN
  GTEST_SKIP() << "ThreadSanitizer takes a signal sent by raise() as asynchronous and delivers it after the "
                  "guarded call has returned; the release suite and the sanitized tier test the guard";
#endif
  int result = -1;
  EXPECT_EQ(guardedModelCall([] { return 7; }, result), 0);
  EXPECT_EQ(result, 7);
  for (int i = 0; i < 3; ++i) {  // again and again: the signal is not left blocked
    EXPECT_EQ(guardedModelCall([]() -> int { std::raise(SIGSEGV); return 0; }, result), SIGSEGV);
    EXPECT_EQ(guardedModelCall([]() -> int { std::raise(SIGFPE); return 0; }, result), SIGFPE);
  }
  EXPECT_EQ(guardedModelCall([] { return 8; }, result), 0);
  EXPECT_EQ(result, 8);
}

TEST(ModelCallGuard, OnAnotherThreadToo) {
  int sig = 0, result = 0;
  std::thread t([&] { sig = guardedModelCall([]() -> int { std::raise(SIGBUS); return 0; }, result); });
  t.join();
  EXPECT_EQ(sig, SIGBUS);
}

TEST(ModelCallGuardDeathTest, OutsideAGuardedCallACrashStillEndsTheProcess) {
  int result = 0;
  guardedModelCall([] { return 0; }, result);  // the handlers are installed by now
  EXPECT_DEATH(std::raise(SIGSEGV), "");
}

Result<BehaviorConfig> mixerWithFault(const std::string& fault) {
  auto node = config::parseYaml("behavior:\n  fmu: " + test::hotMixerFmu() +
                                    "\n  step: 0.01\n  events: {power: power}\n  inject_fault: " + fault + "\n",
                                "test:fault.yaml");
  if (!node) return std::unexpected(node.error());
  return parseBehaviorConfig(**node->at("behavior"));
}

Health endedHealth(FmuBehavior& b) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (b.health().state == HealthState::Running && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  return b.health();
}

class InjectedStepFaults : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(InjectedStepFaults, EndTheModelWithTheReasonAndRefuseLaterPresses) {
  const auto [fault, reason] = GetParam();
  auto cfg = mixerWithFault(std::string("{step: ") + fault + ", at_s: 0.05}");
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto created = FmuBehavior::create(*cfg);
  ASSERT_TRUE(created) << created.error().message;
  FmuBehavior& b = **created;
  ASSERT_TRUE(b.start());
  ASSERT_TRUE(b.send("power"));
  const Health h = endedHealth(b);
  // A discarded step ends the model as one that stopped on its own would; the others fail it.
  ASSERT_EQ(h.state, std::string(fault) == "discard" ? HealthState::Stopped : HealthState::Failed) << h.reason;
  EXPECT_NE(h.reason.find(reason), std::string::npos) << h.reason;
  StateSnapshot s;
  EXPECT_TRUE(b.latest(s)) << "the last good state stays readable";
  auto after = b.send("power");
  ASSERT_FALSE(after);
  EXPECT_NE(after.error().message.find("behaviour"), std::string::npos) << after.error().message;
  b.stop();
  EXPECT_EQ(b.stats().eventsSent, b.stats().eventsDelivered + b.stats().eventsLost) << "every press accounted for";
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, InjectedStepFaults,
    ::testing::Values(std::pair{"crash", "crashed in fmi2DoStep with SIGSEGV (segmentation fault)"},
                      std::pair{"error", "returned fmi2Error: fault injected by behavior.inject_fault (step: error"},
                      std::pair{"discard", "fault injected by behavior.inject_fault (step: discard"}),
    [](const auto& info) { return std::string(info.param.first); });

TEST(InjectedStepFaults, ABadFaultNamesTheKey) {
  auto cfg = mixerWithFault("{step: explode}");
  ASSERT_FALSE(cfg);
  EXPECT_NE(cfg.error().message.find("behavior.inject_fault.step"), std::string::npos) << cfg.error().message;
  EXPECT_NE(cfg.error().message.find("expected error, discard or crash"), std::string::npos);
}

}  // namespace
}  // namespace imp::behavior
