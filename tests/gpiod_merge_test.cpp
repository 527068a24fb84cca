// The gpiod encoder's edges as the kernel queues them (tests/gpio_kernel_fake.hpp: one
// FIFO per line, read line after line, stamps taken before the edges are queued) through
// the driver's merge and decoder - the path of its reader thread and poll(), without
// the thread. Targets: a clockwise cycle split over any number of reads decodes as +4,
// 1000 random splits, 0 wrong; lost edges are counted.
#include <gtest/gtest.h>

#include <random>

#include "drivers/gpiod/gpio_clock.hpp"
#include "drivers/gpiod/gpio_edge_merger.hpp"
#include "drivers/gpiod/quadrature_decoder.hpp"
#include "tests/gpio_kernel_fake.hpp"

namespace imp {
namespace {

using drivers::GpioEdge;
using testing::KernelGpioLines;

constexpr TimestampNs kUs = 1'000;

// Reads the fake at each of `readTimes` (and once more after everything), merging and
// decoding as the driver does; transitions counted one each.
struct Decoded {
  int total = 0;
  std::uint64_t lost = 0;
};
Decoded readAt(KernelGpioLines& lines, const std::vector<TimestampNs>& readTimes, bool merge = true) {
  drivers::GpioEdgeMerger merger;
  drivers::QuadratureEdges decoder(1, 0);
  Decoded d;
  std::vector<GpioEdge> read, ordered;
  for (TimestampNs t : readTimes) {
    lines.setNow(t);
    read.clear();
    ordered.clear();
    auto r = lines.readEdges(read);
    EXPECT_TRUE(r);
    if (merge) merger.add(read, r->completeUntil, ordered);
    for (const GpioEdge& e : merge ? ordered : read) d.total += decoder.onEdge(e);
  }
  d.lost = decoder.lostEdges();
  return d;
}

// One clockwise cycle from 00 (A is line 0, the high bit): B rises, A rises, B falls, A falls.
constexpr int kClockwise[] = {1, 0, 1, 0};

TEST(GpiodMerge, TheKernelsPerLineFifosDecodeBackwardsWithoutTheMerge) {
  // The cycle in one read: the FIFOs give A's two edges, then B's. Decoded in that order
  // (the driver before the merge) it is not +4.
  KernelGpioLines lines({false, false}, 100 * kUs);
  TimestampNs t = 1'000'000;
  for (int line : kClockwise) lines.edge(line, t += 500 * kUs);
  EXPECT_NE(readAt(lines, {t + 1'000'000}, false).total, 4);
  KernelGpioLines again({false, false}, 100 * kUs);
  t = 1'000'000;
  for (int line : kClockwise) again.edge(line, t += 500 * kUs);
  EXPECT_EQ(readAt(again, {t + 1'000'000}).total, 4);
}

TEST(GpiodMerge, AClockwiseCycleSplitOverAnyReadsDecodesAsPlusFour) {
  std::mt19937 rng(31);
  std::uniform_int_distribution<TimestampNs> gap(100 * kUs, 3'000 * kUs), latency(0, 80 * kUs),
      readNs(0, 400 * kUs);
  std::uniform_int_distribution<int> reads(1, 8);
  int wrong = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const TimestampNs allowance = 100 * kUs;  // >= the fake's queue latency, as the seam's must be
    KernelGpioLines lines({false, false}, allowance, readNs(rng));
    TimestampNs t = 1'000'000;
    const TimestampNs first = t + gap.min();
    for (int line : kClockwise) lines.edge(line, t += gap(rng), latency(rng));
    // Reads at random moments over the cycle, then one after it.
    std::uniform_int_distribution<TimestampNs> when(first - 200 * kUs, t + 200 * kUs);
    std::vector<TimestampNs> at(static_cast<std::size_t>(reads(rng)));
    for (TimestampNs& x : at) x = when(rng);
    std::sort(at.begin(), at.end());
    at.push_back(t + 10'000 * kUs);
    const Decoded d = readAt(lines, at);
    if (d.total != 4 || d.lost != 0) ++wrong;
  }
  EXPECT_EQ(wrong, 0);
}

TEST(GpiodMerge, ManyCyclesBothWaysOverRandomReads) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<TimestampNs> gap(100 * kUs, 2'000 * kUs), latency(0, 80 * kUs);
  KernelGpioLines lines({false, false}, 100 * kUs, 50 * kUs);
  TimestampNs t = 1'000'000;
  for (int cycle = 0; cycle < 5; ++cycle)
    for (int line : kClockwise) lines.edge(line, t += gap(rng), latency(rng));
  for (int cycle = 0; cycle < 2; ++cycle)
    for (int line : {0, 1, 0, 1}) lines.edge(line, t += gap(rng), latency(rng));  // counter-clockwise
  std::vector<TimestampNs> at;
  for (TimestampNs x = 1'000'000; x < t; x += 3'000 * kUs) at.push_back(x);  // a read every 3 ms
  at.push_back(t + 10'000 * kUs);
  const Decoded d = readAt(lines, at);
  EXPECT_EQ(d.total, 4 * 5 - 4 * 2);
  EXPECT_EQ(d.lost, 0u);
}

TEST(GpiodMerge, AFullFifoDropsSilentlyAndTheRepeatedLevelIsCounted) {
  // 17 edges on line A before a read: the kernel keeps 16 and drops the 17th; the next
  // edge then reports the level the decoder already has, which is counted as lost.
  KernelGpioLines lines({false, false}, 100 * kUs);
  TimestampNs t = 1'000'000;
  for (int i = 0; i < 17; ++i) lines.edge(0, t += 500 * kUs);
  const TimestampNs firstRead = t + 1'000 * kUs;
  lines.edge(0, t = firstRead + 500 * kUs);  // after the read: A falls, as the decoder thinks it already has
  const Decoded d = readAt(lines, {firstRead, t + 10'000 * kUs});
  EXPECT_EQ(lines.dropped(), 1u);
  EXPECT_EQ(d.lost, 1u);
}

TEST(GpiodMerge, TwoEdgesFasterThanTheIrqThreadReportOneLevelTwice) {
  // A rises and falls 5 us apart; the IRQ thread reads the line 40 us after each stamp,
  // low both times (gpiolib-cdev.c lineevent_irq_thread): two falling events.
  KernelGpioLines lines({false, false}, 100 * kUs);
  lines.edge(0, 1'000'000, 40 * kUs);
  lines.edge(0, 1'005'000, 40 * kUs);
  const Decoded d = readAt(lines, {2'000'000});
  EXPECT_EQ(d.total, 0);
  EXPECT_EQ(d.lost, 2u);
}

TEST(GpioClock, KernelsBefore57StampRealtime) {
  using drivers::GpioEventClock;
  EXPECT_EQ(drivers::eventClockForKernel("5.6.19"), GpioEventClock::Realtime);
  EXPECT_EQ(drivers::eventClockForKernel("4.19.97-v7l+"), GpioEventClock::Realtime);
  EXPECT_EQ(drivers::eventClockForKernel("5.7.0"), GpioEventClock::Monotonic);
  EXPECT_EQ(drivers::eventClockForKernel("6.1.0-13-amd64"), GpioEventClock::Monotonic);
  EXPECT_EQ(drivers::eventClockForKernel("10.0"), GpioEventClock::Monotonic);
  EXPECT_FALSE(drivers::eventClockForKernel("linux"));
  EXPECT_FALSE(drivers::eventClockForKernel("6"));
  // A stamp from a moment ago, against both clocks' now.
  const TimestampNs mono = 5'000'000'000'000, real = 1'766'000'000'000'000'000;
  EXPECT_EQ(drivers::nearestClock(real - 3'000'000, mono, real), GpioEventClock::Realtime);
  EXPECT_EQ(drivers::nearestClock(mono - 3'000'000, mono, real), GpioEventClock::Monotonic);
  EXPECT_EQ(drivers::toMonotonic(real - 3'000'000, GpioEventClock::Realtime, real - mono), mono - 3'000'000);
  EXPECT_EQ(drivers::toMonotonic(42, GpioEventClock::Monotonic, real - mono), 42);
}

}  // namespace
}  // namespace imp
