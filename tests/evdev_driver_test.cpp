// The evdev backend through its seam: the PowerMate's events as the kernel and libevdev
// hand them out (tests/evdev_kernel_fake.hpp), the switch and the knob sharing one
// reader, SYN_DROPPED, unplug, device selection and bad config.
#include <gtest/gtest.h>

#include <linux/input-event-codes.h>

#include "drivers/evdev/evdev_devices.hpp"
#include "drivers/evdev/evdev_frames.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "tests/evdev_kernel_fake.hpp"

namespace imp {
namespace {

using testing::PowerMateEvdev;

class EvdevDevices : public ::testing::Test {
 protected:
  void SetUp() override {
    drivers::registerEvdevDevices(registry, [this](const drivers::EvdevSpec& s) -> Result<std::unique_ptr<drivers::EvdevSource>> {
      spec = s;
      ++opened;
      auto f = std::make_unique<PowerMateEvdev>();
      fake = f.get();
      return std::unique_ptr<drivers::EvdevSource>(std::move(f));
    });
  }
  template <class D>
  Result<std::unique_ptr<D>> open(const std::string& yaml) {
    nodes.push_back(*config::parseYaml(yaml, "rig.yaml"));
    return registry.create<D>({"dev", nodes.back(), context});
  }
  template <class D>
  std::string errorOf(const std::string& yaml) {
    auto d = open<D>(yaml);
    return d ? std::string() : d.error().message;
  }
  DeviceRegistry registry;
  RigContext context;
  std::deque<ParamNode> nodes;
  PowerMateEvdev* fake = nullptr;
  drivers::EvdevSpec spec;
  int opened = 0;
};

constexpr const char* kSwitch = "backend: evdev\nvid: 077d\npid: \"0410\"\ndebounce_ms: 0\n";
constexpr const char* kKnob = "backend: evdev\nvid: 077d\npid: \"0410\"\n";

TEST_F(EvdevDevices, PowerMateTurnsAndPressesThroughOneReader) {
  auto sw = open<Switch>(kSwitch);
  auto knob = open<Encoder>(kKnob);
  ASSERT_TRUE(sw) << sw.error().message;
  ASSERT_TRUE(knob) << knob.error().message;
  EXPECT_EQ(opened, 1);  // one reader for both
  EXPECT_EQ(spec.vendorId, 0x077d);
  EXPECT_EQ(spec.productId, 0x0410);
  EXPECT_EQ((*knob)->info().countsPerRevolution, 94);  // powermate.c: "approximately 94 clicks"
  ASSERT_TRUE((*sw)->start() && (*knob)->start());
  // The URBs of hidapi_driver_test's PowerMate, now as evdev events.
  fake->urb(100, 0x00, 0x03);
  fake->urb(200, 0x01, 0x00);
  fake->urb(300, 0x01, 0xff);  // still pressed: BTN_0 is not passed on again
  fake->urb(400, 0x00, 0x00);
  std::vector<SwitchEvent> presses;
  std::vector<EncoderEvent> turns;
  ASSERT_EQ((*sw)->poll(presses).value(), 2u);
  ASSERT_EQ((*knob)->poll(turns).value(), 2u);  // the knob still sees the frames the switch read
  EXPECT_TRUE(presses[0].pressed);
  EXPECT_EQ(presses[0].timestamp, 200);  // the kernel's stamp, not the read's
  EXPECT_FALSE(presses[1].pressed);
  EXPECT_EQ(presses[1].timestamp, 400);
  EXPECT_EQ(turns[0].delta, 3);
  EXPECT_EQ(turns[0].timestamp, 100);
  EXPECT_EQ(turns[1].delta, -1);
  EXPECT_EQ((*knob)->count(), 2);
  EXPECT_NEAR(turns[1].angleRad, 2 * M_PI * 2 / 94, 1e-12);
}

TEST_F(EvdevDevices, SynDroppedLosesTheDialsCountsAndResyncsTheButton) {
  auto sw = open<Switch>(kSwitch);
  auto knob = open<Encoder>(kKnob);
  ASSERT_TRUE(sw && knob);
  ASSERT_TRUE((*sw)->start() && (*knob)->start());
  // Pressed, then 40 turns of +1 (2 events each) and a release before anyone reads: the
  // 64-event buffer overflows; what is left after the SYN_DROPPED is the newest events.
  TimestampNs t = 1000;
  fake->urb(t, 0x01, 0x00);
  for (int i = 0; i < 40; ++i) fake->urb(t += 1000, 0x01, 0x01);
  fake->urb(t += 1000, 0x00, 0x00);
  std::vector<SwitchEvent> presses;
  std::vector<EncoderEvent> turns;
  ASSERT_TRUE((*sw)->poll(presses));
  ASSERT_TRUE((*knob)->poll(turns));
  // The press and the release both happened in the lost stretch; the switch, never told
  // of the press, stays released, which is the device's state.
  EXPECT_FALSE((*sw)->pressed());
  // The whole stretch's counts are lost, not invented: the kernel discarded what was
  // before the SYN_DROPPED, libevdev what came after it.
  EXPECT_EQ((*knob)->count(), 0);
  EXPECT_NE((*knob)->describe().find("1 SYN_DROPPED"), std::string::npos) << (*knob)->describe();
  fake->urb(t += 1000, 0x00, 0x02);  // and the knob counts on after the resync
  ASSERT_EQ((*knob)->poll(turns).value(), 1u);
  EXPECT_EQ((*knob)->count(), 2);
}

TEST_F(EvdevDevices, AReleaseLostInAnOverflowComesBackFromTheResync) {
  auto sw = open<Switch>(kSwitch);
  ASSERT_TRUE(sw);
  ASSERT_TRUE((*sw)->start());
  fake->urb(1000, 0x01, 0x00);
  std::vector<SwitchEvent> presses;
  ASSERT_EQ((*sw)->poll(presses).value(), 1u);
  ASSERT_TRUE((*sw)->pressed());
  TimestampNs t = 2000;
  fake->urb(t, 0x00, 0x01);  // released while turning, then the buffer overflows
  for (int i = 0; i < 40; ++i) fake->urb(t += 1000, 0x00, 0x01);
  ASSERT_EQ((*sw)->poll(presses).value(), 1u);
  EXPECT_FALSE(presses.back().pressed);
  EXPECT_FALSE((*sw)->pressed());
}

TEST_F(EvdevDevices, UnplugIsDisconnected) {
  auto knob = open<Encoder>(kKnob);
  ASSERT_TRUE(knob);
  ASSERT_TRUE((*knob)->start());
  fake->unplug();
  std::vector<EncoderEvent> turns;
  auto gone = (*knob)->poll(turns);
  ASSERT_FALSE(gone);
  EXPECT_EQ(gone.error().code, ErrorCode::Disconnected);
}

TEST_F(EvdevDevices, OtherCodesAndAStablePath) {
  auto sw = open<Switch>("backend: evdev\ndevice: /dev/input/by-id/usb-x-event-if00\nkey: BTN_LEFT\n");
  ASSERT_TRUE(sw) << sw.error().message;
  EXPECT_EQ(spec.path, "/dev/input/by-id/usb-x-event-if00");
  EXPECT_NE((*sw)->describe().find("key " + std::to_string(BTN_LEFT)), std::string::npos) << (*sw)->describe();
  auto knob = open<Encoder>("backend: evdev\nname: Knob\naxis: REL_WHEEL\ncounts_per_revolution: 24\n");
  ASSERT_TRUE(knob) << knob.error().message;
  EXPECT_EQ(spec.name, "Knob");
}

TEST_F(EvdevDevices, BadConfigNamesTheKey) {
  EXPECT_NE(errorOf<Switch>("backend: evdev\n").find("needs `device`"), std::string::npos);
  EXPECT_NE(errorOf<Switch>("backend: evdev\nvid: 077d\n").find("both `vid` and `pid`"), std::string::npos);
  EXPECT_NE(errorOf<Switch>("backend: evdev\nvid: zz\npid: 1\n").find("rig.yaml:2: vid: expected a USB id"),
            std::string::npos);
  EXPECT_NE(errorOf<Switch>("backend: evdev\nname: k\nkey: BTN_NOPE\n").find("unknown key (e.g. BTN_0) 'BTN_NOPE'"),
            std::string::npos);
  EXPECT_NE(errorOf<Encoder>("backend: evdev\nname: k\naxis: REL_NOPE\n").find("unknown relative axis"), std::string::npos);
  EXPECT_NE(errorOf<Encoder>("backend: evdev\nname: k\ncounts_per_revolution: 0\n").find("must be > 0"), std::string::npos);
  EXPECT_NE(errorOf<Encoder>("backend: evdev\nname: k\ndial_byte: 1\n").find("dial_byte"), std::string::npos);
}

TEST_F(EvdevDevices, TheShippedLabRigsKnobAndSwitchOpenOnEvdev) {
  auto rig = config::loadYaml(std::string(IMP_TEST_CONFIG_DIR) + "/rigs/lab-v4l2-hidapi.yaml");
  ASSERT_TRUE(rig) << rig.error().message;
  auto sw = registry.create<Switch>({"switch", *rig->atPath({"devices", "switch"}).value(), context});
  auto knob = registry.create<Encoder>({"encoder", *rig->atPath({"devices", "encoder"}).value(), context});
  ASSERT_TRUE(sw) << sw.error().message;
  ASSERT_TRUE(knob) << knob.error().message;
  EXPECT_EQ(opened, 1);
  EXPECT_EQ(spec.vendorId, 0x077d);
  EXPECT_EQ(spec.productId, 0x0410);
  EXPECT_EQ((*knob)->info().countsPerRevolution, 94);
}

TEST(EvdevSpec, MatchesByPathNameAndIds) {
  const drivers::EvdevIdentity pm{"/dev/input/event5", "Griffin PowerMate", 0x077d, 0x0410};
  drivers::EvdevSpec byIds;
  byIds.vendorId = 0x077d, byIds.productId = 0x0410;
  EXPECT_TRUE(drivers::evdevMatches(pm, byIds));
  drivers::EvdevSpec byName;
  byName.name = "Griffin PowerMate";
  EXPECT_TRUE(drivers::evdevMatches(pm, byName));
  byName.name = "Griffin SoundKnob";  // powermate.c's name for 077d:04aa
  EXPECT_FALSE(drivers::evdevMatches(pm, byName));
  byIds.productId = 0x04aa;
  EXPECT_FALSE(drivers::evdevMatches(pm, byIds));
  EXPECT_EQ(drivers::describeSpec(byIds), "077d:04aa");
  byIds.name = "Griffin SoundKnob";
  EXPECT_EQ(drivers::describeSpec(byIds), "'Griffin SoundKnob' 077d:04aa");
}

}  // namespace
}  // namespace imp
