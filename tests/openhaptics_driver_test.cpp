// The openhaptics bridge against a fake libHD (tests/fake_libhd) loaded through the
// same dlopen path as the real one (the `library` key): state out of the HD
// scheduler, force in, the clamp, an HD error and a stalled scheduler.
#include <gtest/gtest.h>
#include <dlfcn.h>

#include <chrono>
#include <thread>

#include "drivers/openhaptics/hd_device.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp {
namespace {

struct FakeHd {
  void* lib = dlopen(IMP_FAKE_LIBHD, RTLD_NOW);
  template <class F>
  F fn(const char* name) { return reinterpret_cast<F>(dlsym(lib, name)); }
  void setPosition(double x, double y, double z) { fn<void (*)(double, double, double)>("fakehd_set_position")(x, y, z); }
  void setButtons(int b) { fn<void (*)(int)>("fakehd_set_buttons")(b); }
  Eigen::Vector3d force() { Eigen::Vector3d f; fn<void (*)(double*)>("fakehd_get_force")(f.data()); return f; }
  void failWith(unsigned code) { fn<void (*)(unsigned)>("fakehd_fail")(code); }
  void freeze(bool on) { fn<void (*)(int)>("fakehd_freeze")(on); }
  long ticks() { return fn<long (*)()>("fakehd_ticks")(); }
  void waitTicks(long n) {
    const long until = ticks() + n;
    for (int i = 0; i < 2000 && ticks() < until; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
};

Result<std::unique_ptr<HapticDevice>> open(const std::string& extra, ParamNode& node, RigContext& context) {
  DeviceRegistry registry;
  drivers::openhaptics::registerOpenHaptics(registry);
  node = *config::parseYaml("backend: openhaptics\nlibrary: " IMP_FAKE_LIBHD "\n" + extra, "rig.yaml");
  return registry.create<HapticDevice>({"haptic", node, context});
}

TEST(OpenHaptics, MissingLibraryIsNotInstalledNamingTheKey) {
  DeviceRegistry registry;
  drivers::openhaptics::registerOpenHaptics(registry);
  RigContext context;
  const ParamNode node = *config::parseYaml("backend: openhaptics\nlibrary: /nonexistent/libHD.so\n", "rig.yaml");
  auto dev = registry.create<HapticDevice>({"haptic", node, context});
  ASSERT_FALSE(dev);
  EXPECT_EQ(dev.error().code, ErrorCode::NotFound);
  EXPECT_NE(dev.error().message.find("not installed"), std::string::npos) << dev.error().message;
  EXPECT_NE(dev.error().message.find("rig.yaml:2"), std::string::npos) << dev.error().message;
}

TEST(OpenHaptics, AbsentDeviceReportsHdInitDeviceError) {
  ParamNode node;
  RigContext context;
  auto dev = open("device: absent\n", node, context);
  ASSERT_FALSE(dev);
  EXPECT_NE(dev.error().message.find("hdInitDevice(absent)"), std::string::npos) << dev.error().message;
  EXPECT_NE(dev.error().message.find("fake communication error"), std::string::npos);
}

TEST(OpenHaptics, StateOutForceInThroughTheScheduler) {
  FakeHd fake;
  ASSERT_NE(fake.lib, nullptr);
  fake.setPosition(10, 20, 30);
  fake.setButtons(0x3);
  ParamNode node;
  RigContext context;
  auto dev = open("max_force_n: 2\n", node, context);
  ASSERT_TRUE(dev) << dev.error().message;
  ASSERT_TRUE((*dev)->start());
  auto st = (*dev)->readState();
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_LT((st->T_base_tip.translation() - Eigen::Vector3d(0.01, 0.02, 0.03)).norm(), 1e-12);  // mm -> m
  EXPECT_EQ(st->jointCount, 6);
  EXPECT_DOUBLE_EQ(st->jointAngles[1], 0.2);
  EXPECT_DOUBLE_EQ(st->jointAngles[5], 0.6);  // gimbal after the joints
  EXPECT_EQ(st->buttons, 0x3u);
  auto applied = (*dev)->commandForce({0, 6, 8});  // |f| = 10, clamped to 2
  ASSERT_TRUE(applied);
  EXPECT_NEAR(applied->norm(), 2.0, 1e-12);
  fake.waitTicks(3);
  EXPECT_LT((fake.force() - Eigen::Vector3d(0, 1.2, 1.6)).norm(), 1e-12);  // written inside the frame
  ASSERT_TRUE((*dev)->stop());
  EXPECT_FALSE((*dev)->readState());  // not running
}

TEST(OpenHaptics, HdErrorStopsServoingAndReadsDisconnected) {
  FakeHd fake;
  ParamNode node;
  RigContext context;
  auto dev = open("", node, context);
  ASSERT_TRUE(dev) << dev.error().message;
  ASSERT_TRUE((*dev)->start());
  ASSERT_TRUE((*dev)->readState());
  fake.failWith(0x0201);
  fake.waitTicks(3);
  auto st = (*dev)->readState();
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Disconnected);
  EXPECT_NE(st.error().message.find("0x0201"), std::string::npos) << st.error().message;
  ASSERT_TRUE((*dev)->stop());
}

TEST(OpenHaptics, StalledSchedulerReadsDisconnected) {
  FakeHd fake;
  ParamNode node;
  RigContext context;
  auto dev = open("stale_ms: 20\n", node, context);
  ASSERT_TRUE(dev) << dev.error().message;
  ASSERT_TRUE((*dev)->start());
  ASSERT_TRUE((*dev)->readState());
  fake.freeze(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  auto st = (*dev)->readState();
  fake.freeze(false);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Disconnected);
  EXPECT_NE(st.error().message.find("stale_ms"), std::string::npos);
  ASSERT_TRUE((*dev)->stop());
}

}  // namespace
}  // namespace imp
