// The hidapi backend through its seam: report parsing, the switch and knob of one
// PowerMate-like device sharing its reports, unplug and bad config.
#include <gtest/gtest.h>

#include "drivers/hidapi/hid_devices.hpp"
#include "drivers/hidapi/hid_report.hpp"
#include "runtime/config/yaml_loader.hpp"

namespace imp {
namespace {

using drivers::HidInputReport;

TEST(HidReport, ParsesSwitchBitAndSignedDial) {
  const drivers::HidReportLayout l{-1, 0, 0, 1, 2};
  const std::uint8_t pressedLeft[] = {0x01, 0xfe};  // button down, dial -2
  auto r = drivers::parseHidReport(pressedLeft, l);
  ASSERT_TRUE(r);
  EXPECT_TRUE(*r->pressed);
  EXPECT_EQ(r->dialDelta, -2);
  const std::uint8_t tooShort[] = {0x01};
  EXPECT_FALSE(drivers::parseHidReport(tooShort, l));
  const drivers::HidReportLayout numbered{3, 1, 2, -1, 2};
  const std::uint8_t other[] = {0x02, 0x04}, mine[] = {0x03, 0x04};
  EXPECT_FALSE(drivers::parseHidReport(other, numbered));
  EXPECT_TRUE(*drivers::parseHidReport(mine, numbered)->pressed);  // bit 2 of byte 1
}

struct FakeHid final : drivers::HidSource {
  std::vector<HidInputReport> pending;
  bool unplugged = false;
  Result<std::size_t> read(std::vector<HidInputReport>& out) override {
    if (unplugged) return fail(ErrorCode::Disconnected, "fake HID: unplugged");
    out.insert(out.end(), pending.begin(), pending.end());
    const std::size_t n = pending.size();
    pending.clear();
    return n;
  }
  std::string describe() const override { return "fake HID"; }
};

TEST(HidDevices, SwitchAndKnobOfOneDeviceShareItsReports) {
  DeviceRegistry registry;
  FakeHid* fake = nullptr;
  int opened = 0;
  drivers::registerHidapiDevices(registry, [&](const drivers::HidSpec& s) -> Result<std::unique_ptr<drivers::HidSource>> {
    EXPECT_EQ(s.vendorId, 0x077d);
    EXPECT_EQ(s.productId, 0x0410);
    ++opened;
    auto f = std::make_unique<FakeHid>();
    fake = f.get();
    return std::unique_ptr<drivers::HidSource>(std::move(f));
  });
  RigContext context;
  const ParamNode root;
  const ParamNode sw = *config::parseYaml(
      "backend: hidapi\nvid: 0x077d\npid: \"0410\"\nreport: {switch_byte: 0, switch_bit: 0}\ndebounce_ms: 0\n", "rig.yaml");
  const ParamNode knob = *config::parseYaml("backend: hidapi\nvid: 0x077d\npid: 0x0410\nreport: {dial_byte: 1}\ncounts_per_revolution: 48\n", "rig.yaml");
  auto glove = registry.create<Switch>({"switch", sw, root, context});
  auto encoder = registry.create<Encoder>({"encoder", knob, root, context});
  ASSERT_TRUE(glove) << glove.error().message;
  ASSERT_TRUE(encoder) << encoder.error().message;
  EXPECT_EQ(opened, 1);  // one reader for both
  ASSERT_TRUE((*glove)->start() && (*encoder)->start());
  fake->pending = {{100, {0x00, 0x03}}, {200, {0x01, 0x00}}, {300, {0x01, 0xff}}, {400, {0x00, 0x00}}};
  std::vector<SwitchEvent> presses;
  std::vector<EncoderEvent> turns;
  ASSERT_EQ((*glove)->poll(presses).value(), 2u);
  ASSERT_EQ((*encoder)->poll(turns).value(), 2u);  // the knob still sees the reports the switch read
  EXPECT_TRUE(presses[0].pressed);
  EXPECT_EQ(presses[0].timestamp, 200);
  EXPECT_FALSE(presses[1].pressed);
  EXPECT_EQ((*encoder)->count(), 2);
  EXPECT_EQ(turns[1].delta, -1);
  fake->unplugged = true;
  auto gone = (*glove)->poll(presses);
  ASSERT_FALSE(gone);
  EXPECT_EQ(gone.error().code, ErrorCode::Disconnected);
}

TEST(HidDevices, BadConfigNamesTheKey) {
  DeviceRegistry registry;
  drivers::registerHidapiDevices(registry, [](const drivers::HidSpec&) -> Result<std::unique_ptr<drivers::HidSource>> {
    return std::unique_ptr<drivers::HidSource>(std::make_unique<FakeHid>());
  });
  RigContext context;
  const ParamNode root;
  auto tryConfig = [&](const std::string& yaml) {
    const ParamNode n = *config::parseYaml(yaml, "rig.yaml");
    auto d = registry.create<Switch>({"switch", n, root, context});
    return d ? std::string() : d.error().message;
  };
  EXPECT_NE(tryConfig("backend: hidapi\nvid: 0xzz\npid: 1\nreport: {switch_byte: 0}\n").find("rig.yaml:2: vid: expected a USB id"),
            std::string::npos);
  EXPECT_NE(tryConfig("backend: hidapi\nvid: 1\npid: 1\nreport: {dial_byte: 1}\n").find("needs report.switch_byte"), std::string::npos);
  EXPECT_NE(tryConfig("backend: hidapi\nvid: 1\npid: 1\nreport: {switch_byte: 0, switch_bit: 9}\n").find("switch_bit: must be 0..7"),
            std::string::npos);
}

}  // namespace
}  // namespace imp
