#include <gtest/gtest.h>

#include "hal/switch_debouncer.hpp"

namespace imp {
namespace {

constexpr TimestampNs ms = 1'000'000;

TEST(SwitchDebouncer, BounceInsideTheIntervalIsOneEdge) {
  SwitchDebouncer d(5 * ms);
  auto press = d.onRawEdge(100 * ms, true);
  ASSERT_TRUE(press);
  EXPECT_TRUE(press->pressed);
  EXPECT_EQ(press->sequence, 1u);
  EXPECT_FALSE(d.onRawEdge(101 * ms, false));
  EXPECT_FALSE(d.onRawEdge(102 * ms, true));
  EXPECT_FALSE(d.settle(110 * ms));  // the raw level is pressed, as accepted
  auto release = d.onRawEdge(300 * ms, false);
  ASSERT_TRUE(release);
  EXPECT_FALSE(release->pressed);
  EXPECT_EQ(release->sequence, 2u);
}

TEST(SwitchDebouncer, ShortRealPressIsNotLost) {
  SwitchDebouncer d(5 * ms);
  ASSERT_TRUE(d.onRawEdge(100 * ms, true));
  EXPECT_FALSE(d.onRawEdge(102 * ms, false));  // inside the interval
  EXPECT_FALSE(d.settle(104 * ms));            // not yet settled
  auto release = d.settle(106 * ms);
  ASSERT_TRUE(release);
  EXPECT_FALSE(release->pressed);
  EXPECT_EQ(release->timestamp, 105 * ms);
}

TEST(SwitchDebouncer, ZeroIntervalPassesEveryChange) {
  SwitchDebouncer d(0);
  int events = 0;
  for (int i = 0; i < 6; ++i) events += d.onRawEdge(i * ms, i % 2 == 0) ? 1 : 0;
  EXPECT_EQ(events, 6);
  EXPECT_EQ(d.ignoredEdges(), 0u);
}

// What bench faults' switch_bounce row checks its bounce by: the raw edges that made no event.
TEST(SwitchDebouncer, CountsTheEdgesItTookForBounce) {
  SwitchDebouncer d(5 * ms);
  ASSERT_TRUE(d.onRawEdge(100 * ms, true));
  EXPECT_FALSE(d.onRawEdge(101 * ms, false));  // bounce
  EXPECT_FALSE(d.onRawEdge(102 * ms, true));   // the level it already holds
  EXPECT_EQ(d.ignoredEdges(), 2u);
  ASSERT_TRUE(d.onRawEdge(300 * ms, false));
  EXPECT_EQ(d.ignoredEdges(), 2u);
}

}  // namespace
}  // namespace imp
