// Null devices: present but inert, lifecycle enforced, and reachable through the registry.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "runtime/core/yaml_loader.hpp"
#include "sim_devices/null_devices.hpp"
#include "sim_devices/register_inputs.hpp"

namespace imp::sim {
namespace {

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

TEST(NullDevices, RegistryOffersSimAndNullBackends) {
  DeviceRegistry registry;
  registerSimInputs(registry);
  EXPECT_TRUE(contains(registry.backends<Switch>(), "sim"));
  EXPECT_TRUE(contains(registry.backends<Switch>(), "null"));
  EXPECT_TRUE(contains(registry.backends<Encoder>(), "sim"));
  EXPECT_TRUE(contains(registry.backends<Encoder>(), "null"));
  EXPECT_TRUE(contains(registry.backends<HapticDevice>(), "sim"));
  EXPECT_TRUE(contains(registry.backends<HapticDevice>(), "null"));
  EXPECT_TRUE(contains(registry.backends<Display>(), "null"));
}

TEST(NullDevices, StandInsIgnoreTheParamsOfTheDeviceTheyReplace) {
  auto config = config::parseYaml(R"(
devices:
  switch: {backend: "null", debounce_ms: 5}
  knob: {backend: "null"}
  haptic: {backend: "null", max_force_n: 3.3}
  display: {backend: "null"}
)",
                                  "null_test.yaml");
  ASSERT_TRUE(config.has_value()) << config.error().message;
  DeviceRegistry registry;
  registerSimInputs(registry);
  RigContext context;
  const ParamNode& devices = *config->find("devices");
  auto request = [&](const char* name) {
    return DeviceRequest{name, *devices.find(name), context};
  };
  auto sw = registry.create<Switch>(request("switch"));
  ASSERT_TRUE(sw.has_value()) << sw.error().message;
  EXPECT_NE((*sw)->describe().find("null"), std::string::npos);
  EXPECT_TRUE(registry.create<Encoder>(request("knob")).has_value());
  EXPECT_TRUE(registry.create<HapticDevice>(request("haptic")).has_value());
  EXPECT_TRUE(registry.create<Display>(request("display")).has_value());
}

TEST(NullDevices, SwitchAndEncoderNeverReportAnything) {
  NullSwitch sw("glove");
  std::vector<SwitchEvent> switchEvents;
  auto early = sw.poll(switchEvents);
  ASSERT_FALSE(early.has_value());
  EXPECT_EQ(early.error().code, ErrorCode::InvalidState);
  EXPECT_NE(early.error().message.find("configured"), std::string::npos);
  ASSERT_TRUE(sw.start().has_value());
  EXPECT_EQ(sw.poll(switchEvents).value(), 0u);
  EXPECT_FALSE(sw.pressed());
  EXPECT_TRUE(switchEvents.empty());

  NullEncoder enc("knob");
  std::vector<EncoderEvent> encoderEvents;
  EXPECT_FALSE(enc.poll(encoderEvents).has_value());
  ASSERT_TRUE(enc.start().has_value());
  EXPECT_EQ(enc.poll(encoderEvents).value(), 0u);
  EXPECT_EQ(enc.count(), 0);
  EXPECT_GT(enc.info().countsPerRevolution, 0);
  ASSERT_TRUE(enc.stop().has_value());
  EXPECT_EQ(enc.state(), DeviceState::Stopped);
  EXPECT_FALSE(enc.poll(encoderEvents).has_value());
}

TEST(NullDevices, HapticHasZeroStateAndAppliesNoForce) {
  NullHaptic dev("haptic");
  EXPECT_FALSE(dev.readState().has_value());
  EXPECT_FALSE(dev.commandForce(Eigen::Vector3d(1, 0, 0)).has_value());
  ASSERT_TRUE(dev.start().has_value());
  auto state = dev.readState();
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ(state->jointCount, 0);
  EXPECT_TRUE(state->tipVelocity.isZero());
  EXPECT_TRUE(state->appliedForce.isZero());
  EXPECT_GT(state->timestamp, 0);
  auto force = dev.commandForce(Eigen::Vector3d(1, 2, 3));
  ASSERT_TRUE(force.has_value());
  EXPECT_TRUE(force->isZero());
  EXPECT_EQ(dev.limits().maxForceN, 0);
  EXPECT_TRUE(dev.kinematics().links.empty());
}

TEST(NullDevices, DisplayAcceptsAndCountsFrames) {
  NullDisplay display("display");
  CompositedFrame frame;
  auto early = display.present(frame);
  ASSERT_FALSE(early.has_value());
  EXPECT_NE(early.error().message.find("present"), std::string::npos);
  ASSERT_TRUE(display.start().has_value());
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(display.present(frame).has_value());
  EXPECT_EQ(display.framesPresented(), 3u);
  EXPECT_NE(display.describe().find("3 frames"), std::string::npos);
  ASSERT_TRUE(display.stop().has_value());
  EXPECT_FALSE(display.present(frame).has_value());
  EXPECT_EQ(display.framesPresented(), 3u);
}

}  // namespace
}  // namespace imp::sim
