// The scripted switch: exact timelines through the shared debouncer, bounce and
// disconnect faults, lifecycle misuse and config errors that name the key.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "runtime/core/yaml_loader.hpp"
#include "sim_devices/register_inputs.hpp"
#include "sim_devices/sim_context.hpp"

namespace imp::sim {
namespace {

// A run config with `devices.switch` and `scenario.switch`, and the registry to open it.
struct SwitchRig {
  ParamNode config;
  RigContext context;
  DeviceRegistry registry;

  explicit SwitchRig(const std::string& yaml) {
    auto parsed = config::parseYaml(yaml, "switch_test.yaml");
    EXPECT_TRUE(parsed.has_value()) << parsed.error().message;
    if (parsed) config = std::move(*parsed);
    registerSimInputs(registry);
  }
  DeviceRequest request() {
    if (const ParamNode* scenario = config.find("scenario")) provideScenario(context, *scenario);
    return DeviceRequest{"switch", *config.find("devices")->find("switch"), context};
  }
  Result<std::unique_ptr<Switch>> create() { return registry.create<Switch>(request()); }
  std::shared_ptr<SimClock> clock() { return *sharedClock(request()); }
  TimestampNs at(double simS) { return clock()->toMonotonic(simS); }
};

std::unique_ptr<Switch> startedSwitch(SwitchRig& rig) {
  auto sw = rig.create();
  EXPECT_TRUE(sw.has_value()) << sw.error().message;
  if (!sw) return nullptr;
  EXPECT_TRUE((*sw)->start().has_value());
  return std::move(*sw);
}

std::vector<SwitchEvent> pollAt(SwitchRig& rig, Switch& sw, double simS) {
  rig.clock()->advanceTo(simS);
  std::vector<SwitchEvent> events;
  auto n = sw.poll(events);
  EXPECT_TRUE(n.has_value()) << n.error().message;
  if (n) {
    EXPECT_EQ(*n, events.size());
  }
  return events;
}

const char* kTwoPresses = R"(
devices:
  switch: {backend: sim, debounce_ms: 5}
scenario:
  switch:
    presses: [{at: 1.25, hold: 0.25}, {at: 2.0, hold: 0.125}]
)";

TEST(SimSwitch, DeliversTheScriptedTimelineWithExactTimesAndSequence) {
  SwitchRig rig(kTwoPresses);
  auto sw = startedSwitch(rig);
  ASSERT_NE(sw, nullptr);
  EXPECT_TRUE(pollAt(rig, *sw, 1.0).empty());

  auto first = pollAt(rig, *sw, 1.25);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_TRUE(first[0].pressed);
  EXPECT_EQ(first[0].timestamp, rig.at(1.25));
  EXPECT_EQ(first[0].sequence, 1u);
  EXPECT_TRUE(sw->pressed());

  auto rest = pollAt(rig, *sw, 3.0);
  ASSERT_EQ(rest.size(), 3u);
  EXPECT_FALSE(rest[0].pressed);
  EXPECT_EQ(rest[0].timestamp, rig.at(1.5));
  EXPECT_TRUE(rest[1].pressed);
  EXPECT_EQ(rest[1].timestamp, rig.at(2.0));
  EXPECT_FALSE(rest[2].pressed);
  EXPECT_EQ(rest[2].timestamp, rig.at(2.125));
  for (std::size_t i = 0; i < rest.size(); ++i) EXPECT_EQ(rest[i].sequence, i + 2);
  EXPECT_FALSE(sw->pressed());
  EXPECT_TRUE(pollAt(rig, *sw, 10.0).empty());
}

TEST(SimSwitch, InfoAndDescribeReportTheSetup) {
  SwitchRig rig(kTwoPresses);
  auto sw = rig.create();
  ASSERT_TRUE(sw.has_value()) << sw.error().message;
  EXPECT_EQ((*sw)->info().debounceNs, 5'000'000);
  const std::string text = (*sw)->describe();
  EXPECT_NE(text.find("debounce 5 ms"), std::string::npos) << text;
  EXPECT_NE(text.find("2 scripted presses"), std::string::npos) << text;
}

TEST(SimSwitch, PressShorterThanDebounceIsSettledAfterTheInterval) {
  SwitchRig rig(R"(
devices: {switch: {backend: sim, debounce_ms: 5}}
scenario: {switch: {presses: [{at: 1.0, hold: 0.002}]}}
)");
  auto sw = startedSwitch(rig);
  ASSERT_NE(sw, nullptr);
  auto events = pollAt(rig, *sw, 1.5);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_TRUE(events[0].pressed);
  EXPECT_FALSE(events[1].pressed);
  EXPECT_EQ(events[1].timestamp, rig.at(1.0) + 5'000'000);
}

TEST(SimSwitch, PollOutsideRunningNamesTheState) {
  SwitchRig rig(kTwoPresses);
  auto sw = rig.create();
  ASSERT_TRUE(sw.has_value());
  std::vector<SwitchEvent> events;
  auto before = (*sw)->poll(events);
  ASSERT_FALSE(before.has_value());
  EXPECT_EQ(before.error().code, ErrorCode::InvalidState);
  EXPECT_NE(before.error().message.find("configured"), std::string::npos);
  EXPECT_NE(before.error().message.find("poll"), std::string::npos);

  ASSERT_TRUE((*sw)->start().has_value());
  EXPECT_FALSE((*sw)->start().has_value());  // already running
  ASSERT_TRUE((*sw)->stop().has_value());
  auto after = (*sw)->poll(events);
  ASSERT_FALSE(after.has_value());
  EXPECT_NE(after.error().message.find("stopped"), std::string::npos);
  EXPECT_TRUE(events.empty());
}

std::string bounceConfig(int debounceMs) {
  return "devices:\n  switch: {backend: sim, debounce_ms: " + std::to_string(debounceMs) +
         ", faults: {bounce: {count: 2, interval_ms: 1}}}\n"
         "scenario:\n  switch: {presses: [{at: 1.0, hold: 0.25}, {at: 2.0, hold: 0.25}]}\n";
}

TEST(SimSwitch, BounceWithoutDebounceShowsEveryRawEdge) {
  SwitchRig rig(bounceConfig(0));
  auto sw = startedSwitch(rig);
  ASSERT_NE(sw, nullptr);
  auto events = pollAt(rig, *sw, 1.1);
  // The press edge and two away-and-back bounces, 1 ms apart, ending pressed.
  ASSERT_EQ(events.size(), 5u);
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].pressed, i % 2 == 0) << i;
    EXPECT_EQ(events[i].timestamp, rig.at(1.0) + static_cast<TimestampNs>(i) * 1'000'000);
    EXPECT_EQ(events[i].sequence, i + 1);
  }
  EXPECT_TRUE(sw->pressed());
  EXPECT_EQ(pollAt(rig, *sw, 3.0).size(), 15u);  // release, then the second press and release
  EXPECT_FALSE(sw->pressed());
}

TEST(SimSwitch, DebounceTurnsBouncyPressesIntoOnePressAndRelease) {
  SwitchRig rig(bounceConfig(5));
  auto sw = startedSwitch(rig);
  ASSERT_NE(sw, nullptr);
  auto events = pollAt(rig, *sw, 3.0);
  ASSERT_EQ(events.size(), 4u);
  const double times[] = {1.0, 1.25, 2.0, 2.25};
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].pressed, i % 2 == 0);
    EXPECT_EQ(events[i].timestamp, rig.at(times[i]));
    EXPECT_EQ(events[i].sequence, i + 1);
  }
}

TEST(SimSwitch, DisconnectFailsPollsLosesEdgesAndRecovers) {
  SwitchRig rig(R"(
devices:
  switch: {backend: sim, faults: {disconnect_at: 2.0, reconnect_at: 3.0}}
scenario:
  switch: {presses: [{at: 1.0, hold: 0.5}, {at: 2.25, hold: 0.25}, {at: 3.5, hold: 0.25}]}
)");
  auto sw = startedSwitch(rig);
  ASSERT_NE(sw, nullptr);
  EXPECT_EQ(pollAt(rig, *sw, 1.75).size(), 2u);

  rig.clock()->advanceTo(2.5);
  std::vector<SwitchEvent> events;
  auto down = sw->poll(events);
  ASSERT_FALSE(down.has_value());
  EXPECT_EQ(down.error().code, ErrorCode::Disconnected);
  EXPECT_TRUE(events.empty());

  auto after = pollAt(rig, *sw, 4.0);  // the press inside the window is gone
  ASSERT_EQ(after.size(), 2u);
  EXPECT_TRUE(after[0].pressed);
  EXPECT_EQ(after[0].timestamp, rig.at(3.5));
  EXPECT_EQ(after[0].sequence, 3u);
  EXPECT_EQ(after[1].timestamp, rig.at(3.75));
  EXPECT_EQ(after[1].sequence, 4u);
}

TEST(SimSwitch, ReleaseDuringDisconnectIsSeenOnReconnect) {
  SwitchRig rig(R"(
devices:
  switch: {backend: sim, faults: {disconnect_at: 2.0, reconnect_at: 3.0}}
scenario:
  switch: {presses: [{at: 1.75, hold: 0.5}]}
)");
  auto sw = startedSwitch(rig);
  ASSERT_NE(sw, nullptr);
  auto events = pollAt(rig, *sw, 5.0);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_FALSE(events[1].pressed);
  EXPECT_EQ(events[1].timestamp, rig.at(3.0));  // the level read when it came back
  EXPECT_FALSE(sw->pressed());
}

Error createError(const std::string& yaml) {
  SwitchRig rig(yaml);
  auto sw = rig.create();
  EXPECT_FALSE(sw.has_value());
  return sw ? Error{} : sw.error();
}

TEST(SimSwitch, BadConfigNamesTheKey) {
  auto negative = createError("devices: {switch: {backend: sim, debounce_ms: -1}}");
  EXPECT_EQ(negative.code, ErrorCode::InvalidArgument);
  EXPECT_NE(negative.message.find("debounce_ms"), std::string::npos) << negative.message;
  EXPECT_NE(negative.message.find("switch_test.yaml"), std::string::npos) << negative.message;

  auto text = createError("devices: {switch: {backend: sim, debounce_ms: fast}}");
  EXPECT_NE(text.message.find("debounce_ms"), std::string::npos) << text.message;

  auto typo = createError("devices: {switch: {backend: sim, debounce: 5}}");
  EXPECT_NE(typo.message.find("unknown key 'debounce'"), std::string::npos) << typo.message;

  auto interval = createError(
      "devices: {switch: {backend: sim, faults: {bounce: {count: 2, interval_ms: 0}}}}");
  EXPECT_NE(interval.message.find("interval_ms"), std::string::npos) << interval.message;

  auto hold = createError(
      "devices: {switch: {backend: sim}}\nscenario: {switch: {presses: [{at: 1, hold: 0}]}}");
  EXPECT_NE(hold.message.find("presses[0].hold"), std::string::npos) << hold.message;

  auto overlap = createError(
      "devices: {switch: {backend: sim}}\n"
      "scenario: {switch: {presses: [{at: 1, hold: 1}, {at: 1.5, hold: 1}]}}");
  EXPECT_NE(overlap.message.find("presses[1].at"), std::string::npos) << overlap.message;

  auto reconnect = createError("devices: {switch: {backend: sim, faults: {reconnect_at: 2}}}");
  EXPECT_NE(reconnect.message.find("reconnect_at"), std::string::npos) << reconnect.message;
}

}  // namespace
}  // namespace imp::sim
