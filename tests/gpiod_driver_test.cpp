// The gpiod backend's logic through its seam: a fake GpioLines feeds edges.
#include <gtest/gtest.h>

#include "drivers/gpiod/gpio_devices.hpp"
#include "drivers/gpiod/gpio_probe.hpp"
#include "drivers/gpiod/quadrature_decoder.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp {
namespace {

using drivers::GpioEdge;

struct FakeLines final : drivers::GpioLines {
  std::vector<bool> level;
  std::vector<GpioEdge> pending;
  bool unplugged = false;
  Result<std::vector<bool>> levels() override { return level; }
  Result<std::size_t> readEdges(std::vector<GpioEdge>& out) override {
    if (unplugged) return fail(ErrorCode::Disconnected, "fake chip: gone");
    out.insert(out.end(), pending.begin(), pending.end());
    const std::size_t n = pending.size();
    pending.clear();
    return n;
  }
  std::string describe() const override { return "fake"; }
};

TEST(Quadrature, CountsBothWaysAndRejectsInvalidSteps) {
  drivers::QuadratureDecoder d(4, 0);
  int total = 0;
  for (int cycle = 0; cycle < 3; ++cycle)
    for (int s : {1, 3, 2, 0}) total += d.update(s);  // clockwise Gray sequence
  EXPECT_EQ(total, 3);
  for (int s : {2, 3, 1, 0}) total += d.update(s);  // one cycle back
  EXPECT_EQ(total, 2);
  EXPECT_EQ(d.update(3), 0);  // 00 -> 11: both lines flipped
  EXPECT_EQ(d.invalidTransitions(), 1u);
  drivers::QuadratureDecoder every(1, 0);
  EXPECT_EQ(every.update(1), 1);
  EXPECT_EQ(every.update(0), -1);
}

class GpiodDevices : public ::testing::Test {
 protected:
  template <class D>
  Result<std::unique_ptr<D>> open(const std::string& yaml, std::vector<bool> levels) {
    DeviceRegistry registry;
    drivers::registerGpiodDevices(registry, [&](const drivers::GpioRequest& r) -> Result<std::unique_ptr<drivers::GpioLines>> {
      request = r;
      auto lines = std::make_unique<FakeLines>();
      lines->level = levels;
      fake = lines.get();
      return std::unique_ptr<drivers::GpioLines>(std::move(lines));
    });
    node = *config::parseYaml(yaml, "rig.yaml");
    return registry.create<D>({"dev", node, context});
  }
  ParamNode node, root;
  RigContext context;
  FakeLines* fake = nullptr;
  drivers::GpioRequest request;
};

TEST_F(GpiodDevices, SwitchDebouncesBouncyEdges) {
  auto sw = open<Switch>("backend: gpiod\nchip: gpiochip0\nline: 17\nactive_low: true\nbias: pull-up\ndebounce_ms: 5\n", {false});
  ASSERT_TRUE(sw) << sw.error().message;
  EXPECT_EQ(request.offsets, std::vector<unsigned>{17});
  EXPECT_TRUE(request.activeLow && request.pullUp);
  ASSERT_TRUE((*sw)->start());
  const TimestampNs t = monotonicNowNs() - 1'000'000'000;
  fake->pending = {{t, 0, true}, {t + 300'000, 0, false}, {t + 700'000, 0, true},  // press with bounce
                   {t + 200'000'000, 0, false}, {t + 200'400'000, 0, true}, {t + 200'800'000, 0, false}};
  std::vector<SwitchEvent> events;
  ASSERT_EQ((*sw)->poll(events).value(), 2u);
  EXPECT_TRUE(events[0].pressed);
  EXPECT_EQ(events[0].timestamp, t);
  EXPECT_FALSE(events[1].pressed);
  EXPECT_EQ(events[1].sequence, 2u);
  fake->unplugged = true;
  auto gone = (*sw)->poll(events);
  ASSERT_FALSE(gone);
  EXPECT_EQ(gone.error().code, ErrorCode::Disconnected);
}

TEST_F(GpiodDevices, EncoderTurnsAndCountsInvalidTransitions) {
  auto enc = open<Encoder>("backend: gpiod\nchip: gpiochip0\nlines: [5, 6]\ncounts_per_revolution: 24\n", {false, false});
  ASSERT_TRUE(enc) << enc.error().message;
  ASSERT_TRUE((*enc)->start());
  // Two clockwise cycles: A and B alternate (A is line 0).
  TimestampNs t = 1000;
  for (int cycle = 0; cycle < 2; ++cycle)
    for (auto [line, high] : {std::pair{1, true}, {0, true}, {1, false}, {0, false}}) fake->pending.push_back({t++, line, high});
  std::vector<EncoderEvent> events;
  ASSERT_EQ((*enc)->poll(events).value(), 2u);
  EXPECT_EQ((*enc)->count(), 2);
  EXPECT_NEAR(events.back().angleRad, 2 * M_PI * 2 / 24, 1e-12);
  EXPECT_NE((*enc)->describe().find("0 invalid"), std::string::npos);
}

TEST_F(GpiodDevices, BadConfigNamesTheKey) {
  auto noLine = open<Switch>("backend: gpiod\nchip: gpiochip0\n", {false});
  ASSERT_FALSE(noLine);
  EXPECT_NE(noLine.error().message.find("missing required key 'line'"), std::string::npos);
  auto badBias = open<Switch>("backend: gpiod\nchip: c\nline: 1\nbias: sideways\n", {false});
  EXPECT_NE(badBias.error().message.find("rig.yaml:4: bias: expected 'none' or 'pull-up'"), std::string::npos)
      << badBias.error().message;
  auto oneLine = open<Encoder>("backend: gpiod\nchip: c\nlines: [3]\n", {false, false});
  EXPECT_NE(oneLine.error().message.find("expected two line offsets"), std::string::npos);
}

struct FakeChips final : drivers::GpioChips {
  std::vector<std::string> names() override { return {"gpiochip10", "gpiochip2", "gpiochip0"}; }
  Result<drivers::GpioChipInfo> read(const std::string& name) override {
    if (name == "gpiochip10") return fail(ErrorCode::Io, "cannot open: Permission denied");
    drivers::GpioChipInfo c{name, name == "gpiochip0" ? "pinctrl-bcm2711" : "gpio-mockup-A", 3, {}, ""};
    c.lines = {{0, "ID_SDA", "", false, false, false}, {1, "", "imp", true, false, true}, {2, "", "", false, true, false}};
    return c;
  }
};

TEST(GpioProbe, ListsChipsInNumberOrderWithTheirLines) {
  FakeChips chips;
  const auto found = drivers::probeGpioChips(chips);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].name, "gpiochip0");
  EXPECT_EQ(found[0].label, "pinctrl-bcm2711");
  EXPECT_EQ(found[0].lineCount, 3u);
  EXPECT_EQ(found[0].lines[0].name, "ID_SDA");
  EXPECT_EQ(found[0].lines[1].consumer, "imp");
  EXPECT_EQ(found[1].name, "gpiochip2");  // before gpiochip10
  EXPECT_EQ(found[2].name, "gpiochip10");
  EXPECT_NE(found[2].error.find("Permission denied"), std::string::npos);
  EXPECT_TRUE(found[2].lines.empty());
}

}  // namespace
}  // namespace imp
