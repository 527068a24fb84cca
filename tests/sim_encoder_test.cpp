// The scripted knob: transitions spread over each turn, sign and angle, missed
// transitions (deterministic per seed), disconnects, lifecycle and config errors.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "runtime/core/yaml_loader.hpp"
#include "sim_devices/register_inputs.hpp"
#include "sim_devices/sim_context.hpp"
#include "sim_devices/sim_encoder.hpp"

namespace imp::sim {
namespace {

struct EncoderRig {
  ParamNode config;
  RigContext context;
  DeviceRegistry registry;

  explicit EncoderRig(const std::string& yaml) {
    auto parsed = config::parseYaml(yaml, "encoder_test.yaml");
    EXPECT_TRUE(parsed.has_value()) << parsed.error().message;
    if (parsed) config = std::move(*parsed);
    registerSimInputs(registry);
  }
  DeviceRequest request() {
    if (const ParamNode* scenario = config.find("scenario")) provideScenario(context, *scenario);
    return DeviceRequest{"knob", *config.find("devices")->find("knob"), context};
  }
  Result<std::unique_ptr<Encoder>> create() { return registry.create<Encoder>(request()); }
  std::shared_ptr<SimClock> clock() { return *sharedClock(request()); }
};

std::unique_ptr<Encoder> startedEncoder(EncoderRig& rig) {
  auto enc = rig.create();
  EXPECT_TRUE(enc.has_value()) << enc.error().message;
  if (!enc) return nullptr;
  EXPECT_TRUE((*enc)->start().has_value());
  return std::move(*enc);
}

std::vector<EncoderEvent> pollAt(EncoderRig& rig, Encoder& enc, double simS) {
  rig.clock()->advanceTo(simS);
  std::vector<EncoderEvent> events;
  auto n = enc.poll(events);
  EXPECT_TRUE(n.has_value()) << n.error().message;
  if (n) {
    EXPECT_EQ(*n, events.size());
  }
  return events;
}

TEST(SimEncoder, TurnIsSpreadEvenlyWithConsistentCountsAndAngles) {
  EncoderRig rig(R"(
devices: {knob: {backend: sim}}
scenario: {encoder: {turns: [{at: 4.0, duration: 0.5, counts: 24}]}}
)");
  auto enc = startedEncoder(rig);
  ASSERT_NE(enc, nullptr);
  EXPECT_EQ(enc->info().countsPerRevolution, 96);
  EXPECT_TRUE(pollAt(rig, *enc, 4.0).empty());

  auto half = pollAt(rig, *enc, 4.25);
  ASSERT_EQ(half.size(), 12u);
  auto rest = pollAt(rig, *enc, 5.0);
  ASSERT_EQ(rest.size(), 12u);
  half.insert(half.end(), rest.begin(), rest.end());
  const TimestampNs start = rig.clock()->toMonotonic(4.0);
  for (std::size_t i = 0; i < half.size(); ++i) {
    const auto k = static_cast<std::int64_t>(i + 1);
    EXPECT_EQ(half[i].timestamp, start + 500'000'000 * k / 24);
    EXPECT_EQ(half[i].delta, 1);
    EXPECT_EQ(half[i].count, k);
    EXPECT_DOUBLE_EQ(half[i].angleRad, static_cast<double>(k) * 2 * std::numbers::pi / 96);
    EXPECT_EQ(half[i].sequence, i + 1);
  }
  EXPECT_EQ(enc->count(), 24);
  EXPECT_DOUBLE_EQ(half.back().angleRad, std::numbers::pi / 2);  // a quarter turn
}

TEST(SimEncoder, CounterClockwiseTurnsCountDown) {
  EncoderRig rig(R"(
devices: {knob: {backend: sim, counts_per_revolution: 48}}
scenario:
  encoder: {turns: [{at: 1.0, duration: 0.5, counts: 12}, {at: 2.0, duration: 1.0, counts: -36}]}
)");
  auto enc = startedEncoder(rig);
  ASSERT_NE(enc, nullptr);
  auto events = pollAt(rig, *enc, 5.0);
  ASSERT_EQ(events.size(), 48u);
  EXPECT_EQ(events[12].delta, -1);
  EXPECT_EQ(events[12].count, 11);
  EXPECT_EQ(events.back().count, -24);
  EXPECT_DOUBLE_EQ(events.back().angleRad, -std::numbers::pi);  // half a turn back
  EXPECT_EQ(enc->count(), -24);
}

std::string missConfig(int seed) {
  return "devices:\n  knob: {backend: sim, faults: {missed_transition_probability: 0.3, seed: " +
         std::to_string(seed) +
         "}}\n"
         "scenario: {encoder: {turns: [{at: 1.0, duration: 1.0, counts: 200}]}}\n";
}

std::vector<EncoderEvent> runMisses(int seed, std::size_t* dropped = nullptr) {
  EncoderRig rig(missConfig(seed));
  auto enc = startedEncoder(rig);
  if (enc == nullptr) return {};
  auto events = pollAt(rig, *enc, 3.0);
  if (dropped != nullptr) *dropped = dynamic_cast<SimEncoder&>(*enc).droppedTransitions();
  return events;
}

TEST(SimEncoder, MissedTransitionsLoseCountsDeterministicallyPerSeed) {
  std::size_t dropped = 0;
  auto a = runMisses(7, &dropped);
  ASSERT_FALSE(a.empty());
  EXPECT_LT(a.back().count, 200);
  EXPECT_GT(a.back().count, 100);  // about 30 % lost, not most
  EXPECT_EQ(static_cast<std::size_t>(a.back().count) + dropped, 200u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].count, static_cast<std::int64_t>(i + 1));  // no jumps: a miss is just absent
    EXPECT_EQ(a[i].sequence, i + 1);
  }

  auto b = runMisses(7);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a[i].timestamp - a[0].timestamp, b[i].timestamp - b[0].timestamp);

  auto c = runMisses(8);
  bool differs = c.size() != a.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i)
    differs = a[i].timestamp - a[0].timestamp != c[i].timestamp - c[0].timestamp;
  EXPECT_TRUE(differs);
}

TEST(SimEncoder, DisconnectFailsPollsLosesTransitionsAndRecovers) {
  EncoderRig rig(R"(
devices:
  knob: {backend: sim, faults: {disconnect_at: 1.25, reconnect_at: 1.55}}
scenario: {encoder: {turns: [{at: 1.0, duration: 1.0, counts: 10}]}}
)");
  auto enc = startedEncoder(rig);
  ASSERT_NE(enc, nullptr);
  EXPECT_EQ(pollAt(rig, *enc, 1.22).size(), 2u);

  rig.clock()->advanceTo(1.3);
  std::vector<EncoderEvent> events;
  auto down = enc->poll(events);
  ASSERT_FALSE(down.has_value());
  EXPECT_EQ(down.error().code, ErrorCode::Disconnected);

  auto after = pollAt(rig, *enc, 2.5);  // 1.3, 1.4 and 1.5 s fell in the window
  ASSERT_EQ(after.size(), 5u);
  EXPECT_EQ(after.front().timestamp, rig.clock()->toMonotonic(1.0) + 600'000'000);
  EXPECT_EQ(after.front().count, 3);
  EXPECT_EQ(after.front().sequence, 3u);
  EXPECT_EQ(enc->count(), 7);
}

TEST(SimEncoder, PollBeforeStartNamesTheState) {
  EncoderRig rig("devices: {knob: {backend: sim}}");
  auto enc = rig.create();
  ASSERT_TRUE(enc.has_value());
  std::vector<EncoderEvent> events;
  auto r = (*enc)->poll(events);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::InvalidState);
  EXPECT_NE(r.error().message.find("configured"), std::string::npos);
  EXPECT_NE((*enc)->describe().find("96 counts/rev"), std::string::npos);
}

TEST(SimEncoder, BadConfigNamesTheKey) {
  auto errorOf = [](const std::string& yaml) {
    EncoderRig rig(yaml);
    auto enc = rig.create();
    EXPECT_FALSE(enc.has_value());
    return enc ? std::string() : enc.error().message;
  };
  auto cpr = errorOf("devices: {knob: {backend: sim, counts_per_revolution: 0}}");
  EXPECT_NE(cpr.find("counts_per_revolution"), std::string::npos) << cpr;
  auto p = errorOf(
      "devices: {knob: {backend: sim, faults: {missed_transition_probability: 1.5}}}");
  EXPECT_NE(p.find("missed_transition_probability"), std::string::npos) << p;
  auto counts = errorOf(
      "devices: {knob: {backend: sim}}\n"
      "scenario: {encoder: {turns: [{at: 1, duration: 1, counts: 1.5}]}}");
  EXPECT_NE(counts.find("turns[0].counts"), std::string::npos) << counts;
  auto typo = errorOf("devices: {knob: {backend: sim, count_per_revolution: 96}}");
  EXPECT_NE(typo.find("unknown key 'count_per_revolution'"), std::string::npos) << typo;
}

}  // namespace
}  // namespace imp::sim
