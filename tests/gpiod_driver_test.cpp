// The gpiod backend's devices through its seam: a fake that queues edges per line as the
// kernel does (tests/gpio_kernel_fake.hpp), read by the devices' reader threads.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "drivers/gpiod/gpio_devices.hpp"
#include "drivers/gpiod/gpio_probe.hpp"
#include "drivers/gpiod/quadrature_decoder.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "tests/gpio_kernel_fake.hpp"

namespace imp {
namespace {

using drivers::GpioEdge;
using testing::KernelGpioLines;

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
      auto lines = std::make_unique<KernelGpioLines>(levels, 100'000);
      lines->clockFromHost = true;
      fake = lines.get();
      return std::unique_ptr<drivers::GpioLines>(std::move(lines));
    });
    node = *config::parseYaml(yaml, "rig.yaml");
    return registry.create<D>({"dev", node, context});
  }
  // Polls (the reader thread fills the queue) until `n` events came or a second passed.
  template <class D, class E>
  static std::size_t pollFor(D& device, std::vector<E>& events, std::size_t n) {
    const TimestampNs until = monotonicNowNs() + 1'000'000'000;
    while (events.size() < n && monotonicNowNs() < until) {
      if (!device.poll(events)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return events.size();
  }
  ParamNode node, root;
  RigContext context;
  KernelGpioLines* fake = nullptr;
  drivers::GpioRequest request;
};

TEST_F(GpiodDevices, SwitchDebouncesBouncyEdges) {
  auto sw = open<Switch>("backend: gpiod\nchip: gpiochip0\nline: 17\nactive_low: true\nbias: pull-up\ndebounce_ms: 5\n", {false});
  ASSERT_TRUE(sw) << sw.error().message;
  EXPECT_EQ(request.offsets, std::vector<unsigned>{17});
  EXPECT_TRUE(request.activeLow && request.pullUp);
  const TimestampNs t = monotonicNowNs() - 1'000'000'000;
  for (TimestampNs dt : {0, 300'000, 700'000, 200'000'000, 200'400'000, 200'800'000}) fake->edge(0, t + dt);  // press and release, bouncing
  ASSERT_TRUE((*sw)->start());
  std::vector<SwitchEvent> events;
  ASSERT_EQ(pollFor(**sw, events, 2), 2u);
  EXPECT_TRUE(events[0].pressed);
  EXPECT_EQ(events[0].timestamp, t);
  EXPECT_FALSE(events[1].pressed);
  EXPECT_EQ(events[1].sequence, 2u);
  fake->unplug();
  const TimestampNs until = monotonicNowNs() + 1'000'000'000;
  Result<std::size_t> gone = (*sw)->poll(events);
  while (gone && monotonicNowNs() < until) gone = (*sw)->poll(events);
  ASSERT_FALSE(gone);
  EXPECT_EQ(gone.error().code, ErrorCode::Disconnected);
}

TEST_F(GpiodDevices, EncoderTurnsThroughItsReaderThread) {
  auto enc = open<Encoder>("backend: gpiod\nchip: gpiochip0\nlines: [5, 6]\ncounts_per_revolution: 24\n", {false, false});
  ASSERT_TRUE(enc) << enc.error().message;
  // Two clockwise cycles (A is line 0): B rises, A rises, B falls, A falls.
  TimestampNs t = monotonicNowNs() - 500'000'000;
  for (int cycle = 0; cycle < 2; ++cycle)
    for (int line : {1, 0, 1, 0}) fake->edge(line, t += 1'000'000);
  ASSERT_TRUE((*enc)->start());
  std::vector<EncoderEvent> events;
  ASSERT_EQ(pollFor(**enc, events, 2), 2u);
  EXPECT_EQ((*enc)->count(), 2);
  EXPECT_NEAR(events.back().angleRad, 2 * M_PI * 2 / 24, 1e-12);
  EXPECT_NE((*enc)->describe().find("0 edges lost"), std::string::npos) << (*enc)->describe();
  ASSERT_TRUE((*enc)->stop());
  ASSERT_TRUE((*enc)->start());  // the reader thread starts again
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
