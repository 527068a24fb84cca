// The hidapi backend through its seam: report parsing, the switch and knob of one HID
// knob sharing its reports, unplug and bad config. The knob here is a Contour
// ShuttleXpress-like 0b33:0020, not the Griffin PowerMate these tests used to name: the
// kernel never gives the PowerMate a hidraw node (hid-quirks.c hid_ignore_list; it is an
// input device, tests/evdev_driver_test.cpp).
#include <gtest/gtest.h>

#include "drivers/hidapi/hid_devices.hpp"
#include "drivers/hidapi/hid_probe.hpp"
#include "drivers/hidapi/hid_report.hpp"
#include "runtime/core/yaml_loader.hpp"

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
    EXPECT_EQ(s.vendorId, 0x0b33);
    EXPECT_EQ(s.productId, 0x0020);
    ++opened;
    auto f = std::make_unique<FakeHid>();
    fake = f.get();
    return std::unique_ptr<drivers::HidSource>(std::move(f));
  });
  RigContext context;
  const ParamNode root;
  const ParamNode sw = *config::parseYaml(
      "backend: hidapi\nvid: 0x0b33\npid: \"0020\"\nreport: {switch_byte: 0, switch_bit: 0}\ndebounce_ms: 0\n", "rig.yaml");
  const ParamNode knob = *config::parseYaml("backend: hidapi\nvid: 0x0b33\npid: 0x0020\nreport: {dial_byte: 1}\ncounts_per_revolution: 48\n", "rig.yaml");
  auto glove = registry.create<Switch>({"switch", sw, context});
  auto encoder = registry.create<Encoder>({"encoder", knob, context});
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
    auto d = registry.create<Switch>({"switch", n, context});
    return d ? std::string() : d.error().message;
  };
  EXPECT_NE(tryConfig("backend: hidapi\nvid: 0xzz\npid: 1\nreport: {switch_byte: 0}\n").find("rig.yaml:2: vid: expected a USB id"),
            std::string::npos);
  EXPECT_NE(tryConfig("backend: hidapi\nvid: 1\npid: 1\nreport: {dial_byte: 1}\n").find("needs report.switch_byte"), std::string::npos);
  EXPECT_NE(tryConfig("backend: hidapi\nvid: 1\npid: 1\nreport: {switch_byte: 0, switch_bit: 9}\n").find("switch_bit: must be 0..7"),
            std::string::npos);
  // A knob's counts per revolution are its own: no default to be wrong by.
  const ParamNode knob = *config::parseYaml("backend: hidapi\nvid: 1\npid: 1\nreport: {dial_byte: 1}\n", "rig.yaml");
  auto noCount = registry.create<Encoder>({"encoder", knob, context});
  ASSERT_FALSE(noCount);
  EXPECT_NE(noCount.error().message.find("counts_per_revolution"), std::string::npos) << noCount.error().message;
}

TEST(HidProbe, MergesUsagesPerNodeConvertsNamesAndSortsById) {
  using drivers::HidEnumEntry;
  // A HID knob and a two-usage keyboard node, as hid_enumerate(0, 0) lists them on hidraw.
  const std::vector<HidEnumEntry> entries = {
      {"/dev/hidraw3", 0x046d, 0xc52b, 0x1201, L"", L"Logitech", L"USB Receiver", 0x01, 0x06, 2, "usb"},
      {"/dev/hidraw1", 0x0b33, 0x0020, 0x0108, L"SX-0042", L"Contour Design", L"ShuttleXpress", 0x0c,
       0x01, 0, "usb"},
      {"/dev/hidraw3", 0x046d, 0xc52b, 0x1201, L"", L"Logitech", L"USB Receiver", 0x0c, 0x01, 2, "usb"},
      {"/dev/hidraw3", 0x046d, 0xc52b, 0x1201, L"", L"Logitech", L"USB Receiver", 0x0c, 0x01, 2, "usb"},
      {"/dev/hidraw0", 0x046d, 0xc52b, 0x1201, L"", L"Logitech", L"Gl\u00f6ve \u2022 switch", 0xff00, 0x01, 1, ""},
  };
  auto found = drivers::probeHidDevices([&] { return Result<std::vector<HidEnumEntry>>(entries); });
  ASSERT_TRUE(found) << found.error().message;
  ASSERT_EQ(found->size(), 3u);
  EXPECT_EQ((*found)[0].path, "/dev/hidraw0");  // 046d:c52b before 0b33:0020, then by path
  EXPECT_EQ((*found)[0].product, "Gl\xc3\xb6ve \xe2\x80\xa2 switch");  // UTF-8
  EXPECT_EQ((*found)[1].path, "/dev/hidraw3");
  EXPECT_EQ((*found)[1].usages, (std::vector<std::pair<int, int>>{{0x01, 0x06}, {0x0c, 0x01}}));
  const drivers::HidDeviceInfo& knob = (*found)[2];
  EXPECT_EQ(drivers::hexUsbId(knob.vendorId, knob.productId), "0b33:0020");
  EXPECT_EQ(knob.serial, "SX-0042");
  EXPECT_EQ(knob.manufacturer, "Contour Design");
  EXPECT_EQ(knob.interfaceNumber, 0);
  EXPECT_EQ(knob.bus, "usb");
  auto none = drivers::probeHidDevices([] { return Result<std::vector<HidEnumEntry>>(std::vector<HidEnumEntry>{}); });
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->empty());
  auto broken = drivers::probeHidDevices([] { return Result<std::vector<HidEnumEntry>>(fail(ErrorCode::Io, "hid_init failed")); });
  EXPECT_FALSE(broken);
}

}  // namespace
}  // namespace imp
