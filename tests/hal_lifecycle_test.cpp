#include <gtest/gtest.h>

#include "hal/lifecycle.hpp"

namespace imp {
namespace {

TEST(Lifecycle, WalksConfiguredRunningStoppedAndRestarts) {
  Lifecycle life("camera");
  EXPECT_EQ(life.state(), DeviceState::Configured);
  ASSERT_TRUE(life.toRunning());
  EXPECT_EQ(life.state(), DeviceState::Running);
  ASSERT_TRUE(life.toStopped());
  EXPECT_EQ(life.state(), DeviceState::Stopped);
  ASSERT_TRUE(life.toRunning());
}

TEST(Lifecycle, MisuseIsAnErrorNamingDeviceAndState) {
  Lifecycle life("camera");
  auto stop = life.toStopped();
  ASSERT_FALSE(stop);
  EXPECT_EQ(stop.error().code, ErrorCode::InvalidState);
  EXPECT_NE(stop.error().message.find("camera"), std::string::npos);
  EXPECT_NE(stop.error().message.find("configured"), std::string::npos);
  ASSERT_TRUE(life.toRunning());
  auto again = life.toRunning();
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("running"), std::string::npos);
  auto acquire = Lifecycle("x").require(DeviceState::Running, "acquire");
  ASSERT_FALSE(acquire);
  EXPECT_NE(acquire.error().message.find("acquire() needs state running, but it is configured"), std::string::npos);
}

}  // namespace
}  // namespace imp
