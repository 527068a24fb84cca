// The openhaptics bridge against a fake libHD (tests/fake_libhd) loaded through the
// same dlopen path as the real one (the `library` key): state out of the HD
// scheduler, force in, the clamp, the HD error codes of HD/hdDefines.h sorted as
// HDU/hduError.h's hduIsForceError / hduIsSchedulerError sort them, the calibration
// (hdCheckCalibration / hdUpdateCalibration), the device's own force limits and a
// stalled scheduler.
#include <gtest/gtest.h>
#include <dlfcn.h>

#include <chrono>
#include <thread>

#include "drivers/openhaptics/hd_device.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp {
namespace {

using namespace drivers::openhaptics;

struct FakeHd {
  void* lib = dlopen(IMP_FAKE_LIBHD, RTLD_NOW);
  FakeHd() { fn<void (*)()>("fakehd_reset")(); }
  template <class F>
  F fn(const char* name) { return reinterpret_cast<F>(dlsym(lib, name)); }
  void setPosition(double x, double y, double z) { fn<void (*)(double, double, double)>("fakehd_set_position")(x, y, z); }
  void setButtons(int b) { fn<void (*)(int)>("fakehd_set_buttons")(b); }
  Eigen::Vector3d force() { Eigen::Vector3d f; fn<void (*)(double*)>("fakehd_get_force")(f.data()); return f; }
  void failWith(unsigned code) { fn<void (*)(unsigned)>("fakehd_fail")(code); }
  void freeze(bool on) { fn<void (*)(int)>("fakehd_freeze")(on); }
  long ticks() { return fn<long (*)()>("fakehd_ticks")(); }
  void setCalibration(unsigned state, int styles) { fn<void (*)(unsigned, int)>("fakehd_set_calibration")(state, styles); }
  void setNominalForces(double peak, double continuous) { fn<void (*)(double, double)>("fakehd_set_nominal_forces")(peak, continuous); }
  long zeroForceFrames() { return fn<long (*)()>("fakehd_zero_force_frames")(); }
  int updateCalls(unsigned* last) { return fn<int (*)(unsigned*)>("fakehd_update_calls")(last); }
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
  EXPECT_NE(dev.error().message.find("HD_COMM_ERROR"), std::string::npos) << dev.error().message;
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

// Every code of HD/hdDefines.h (OpenHaptics 3.30). Force: hduIsForceError's four
// (hduError.cpp) and HD_EXCEEDED_MAX_FORCE_IMPULSE, the header's fifth force error.
// Fatal: hduIsSchedulerError's five, and HD_DEVICE_FAULT (ours).
TEST(OpenHaptics, EveryHeaderErrorCodeIsSorted) {
  const std::pair<HDerror, HdErrorKind> codes[] = {
      {0x0100, HdErrorKind::Other}, {0x0101, HdErrorKind::Other}, {0x0102, HdErrorKind::Other},
      {0x0103, HdErrorKind::Other}, {0x0104, HdErrorKind::Other},
      {0x0200, HdErrorKind::Force}, {0x0201, HdErrorKind::Force}, {0x0202, HdErrorKind::Force},
      {0x0203, HdErrorKind::Force}, {0x0204, HdErrorKind::Force},
      {0x0300, HdErrorKind::Fatal}, {0x0301, HdErrorKind::Other}, {0x0302, HdErrorKind::Fatal},
      {0x0303, HdErrorKind::Fatal}, {0x0304, HdErrorKind::Fatal},
      {0x0400, HdErrorKind::Other}, {0x0401, HdErrorKind::Other}, {0x0402, HdErrorKind::Other},
      {0x0500, HdErrorKind::Fatal}, {0x0501, HdErrorKind::Fatal}, {0x0600, HdErrorKind::Other}};
  for (auto [code, kind] : codes) {
    EXPECT_EQ(classifyHdError(code), kind) << std::hex << code;
    EXPECT_NE(hdErrorName(code), nullptr) << std::hex << code;
  }
  EXPECT_STREQ(hdErrorName(0x0201), "HD_EXCEEDED_MAX_FORCE");
  EXPECT_STREQ(hdErrorName(0x0302), "HD_COMM_ERROR");
  EXPECT_EQ(HD_CALIBRATION_OK, 0x5000u);
  EXPECT_EQ(HD_CALIBRATION_NEEDS_MANUAL_INPUT, 0x5002u);
  EXPECT_EQ(HD_NOMINAL_MAX_CONTINUOUS_FORCE, 0x2604u);
  EXPECT_EQ(pickCalibrationStyle(HD_CALIBRATION_INKWELL | HD_CALIBRATION_ENCODER_RESET), HD_CALIBRATION_INKWELL);
  EXPECT_EQ(pickCalibrationStyle(HD_CALIBRATION_AUTO | HD_CALIBRATION_INKWELL), HD_CALIBRATION_AUTO);
}

// A device opened with the default config, started and holding 0.5 N along x; null
// (with the failure recorded) if any step fails.
std::unique_ptr<HapticDevice> startHolding(ParamNode& node, RigContext& context) {
  auto dev = open("", node, context);
  if (!dev) return ADD_FAILURE() << dev.error().message, nullptr;
  if (!(*dev)->start() || !(*dev)->readState() || !(*dev)->commandForce({0.5, 0, 0})) return ADD_FAILURE(), nullptr;
  return std::move(*dev);
}

TEST(OpenHaptics, ForceErrorsZeroOneFrameAndServoingGoesOn) {
  FakeHd fake;
  ParamNode node;
  RigContext context;
  auto dev = startHolding(node, context);
  ASSERT_NE(dev, nullptr);
  fake.waitTicks(3);
  for (HDerror code : {HD_WARM_MOTORS, HD_EXCEEDED_MAX_FORCE, HD_EXCEEDED_MAX_FORCE_IMPULSE, HD_EXCEEDED_MAX_VELOCITY,
                       HD_FORCE_ERROR}) {
    const long zeros = fake.zeroForceFrames();
    fake.failWith(code);
    fake.waitTicks(4);
    auto st = dev->readState();
    ASSERT_TRUE(st) << std::hex << code << ": " << st.error().message;
    EXPECT_EQ(fake.zeroForceFrames() - zeros, 1) << std::hex << code << ": the force is zero for one frame";
    EXPECT_LT((fake.force() - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12) << std::hex << code << ": then it is back";
  }
  auto* hd = dynamic_cast<HdDevice*>(dev.get());
  ASSERT_NE(hd, nullptr);
  EXPECT_EQ(hd->forceErrors(), 5);
  EXPECT_NE(dev->describe().find("5 force errors recovered, last HD_FORCE_ERROR"), std::string::npos) << dev->describe();
  ASSERT_TRUE(dev->stop());
}

TEST(OpenHaptics, CommunicationAndSchedulerErrorsDisconnect) {
  for (HDerror code : {HD_COMM_ERROR, HD_COMM_CONFIG_ERROR, HD_TIMER_ERROR, HD_INVALID_PRIORITY, HD_SCHEDULER_FULL,
                       HD_DEVICE_FAULT}) {
    FakeHd fake;
    ParamNode node;
    RigContext context;
    auto dev = startHolding(node, context);
    ASSERT_NE(dev, nullptr);
    fake.failWith(code);
    fake.waitTicks(3);
    auto st = dev->readState();
    ASSERT_FALSE(st) << std::hex << code;
    EXPECT_EQ(st.error().code, ErrorCode::Disconnected);
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%04x", code);
    EXPECT_NE(st.error().message.find(hex), std::string::npos) << st.error().message;
    EXPECT_NE(st.error().message.find(hdErrorName(code)), std::string::npos) << st.error().message;
    ASSERT_TRUE(dev->stop());
  }
}

// 1 N along y, commanded through a fresh readState, reaches the fake's HD_CURRENT_FORCE.
void expectForceGoesOut(HapticDevice& dev, FakeHd& fake) {
  ASSERT_TRUE(dev.readState());
  EXPECT_NEAR(dev.commandForce({0, 1, 0})->norm(), 1.0, 1e-12);
  fake.waitTicks(3);
  EXPECT_LT((fake.force() - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
}

TEST(OpenHaptics, ACalibrationThatNeedsAnUpdateIsUpdatedWithTheDevicesStyle) {
  FakeHd fake;
  fake.setCalibration(HD_CALIBRATION_NEEDS_UPDATE, HD_CALIBRATION_INKWELL | HD_CALIBRATION_ENCODER_RESET);
  ParamNode node;
  RigContext context;
  auto dev = open("", node, context);
  ASSERT_TRUE(dev) << dev.error().message;
  ASSERT_TRUE((*dev)->start());
  fake.waitTicks(3);
  unsigned style = 0;
  EXPECT_EQ(fake.updateCalls(&style), 1);
  EXPECT_EQ(style, unsigned(HD_CALIBRATION_INKWELL));
  expectForceGoesOut(**dev, fake);
  ASSERT_TRUE((*dev)->stop());
}

TEST(OpenHaptics, ACalibrationThatNeedsTheInkwellHoldsTheForceAtZero) {
  FakeHd fake;
  fake.setCalibration(HD_CALIBRATION_NEEDS_MANUAL_INPUT, HD_CALIBRATION_INKWELL);
  ParamNode node;
  RigContext context;
  auto dev = open("", node, context);
  ASSERT_TRUE(dev) << dev.error().message;
  ASSERT_TRUE((*dev)->start());
  ASSERT_TRUE((*dev)->readState()) << "the pose still reads";
  EXPECT_EQ((*dev)->commandForce({0, 1, 0}).value(), Eigen::Vector3d::Zero());
  fake.waitTicks(3);
  EXPECT_EQ(fake.force(), Eigen::Vector3d::Zero());
  EXPECT_NE((*dev)->describe().find("inkwell"), std::string::npos) << (*dev)->describe();
  EXPECT_EQ(fake.updateCalls(nullptr), 0) << "manual input is the user's, not an update";
  fake.setCalibration(HD_CALIBRATION_OK, HD_CALIBRATION_INKWELL);  // the stylus went into the inkwell
  fake.waitTicks(3);
  expectForceGoesOut(**dev, fake);
  ASSERT_TRUE((*dev)->stop());
}

TEST(OpenHaptics, TheForceLimitIsTheDevicesOwn) {
  FakeHd fake;
  fake.setNominalForces(2.5, 0.6);
  ParamNode node;
  RigContext context;
  auto dev = open("", node, context);
  ASSERT_TRUE(dev) << dev.error().message;
  EXPECT_DOUBLE_EQ((*dev)->limits().maxForceN, 2.5);
  EXPECT_NE((*dev)->describe().find("2.5 N peak, 0.6 N continuous"), std::string::npos) << (*dev)->describe();
  dev->reset();
  auto lower = open("max_force_n: 2\n", node, context);
  ASSERT_TRUE(lower);
  EXPECT_DOUBLE_EQ((*lower)->limits().maxForceN, 2.0);
  lower->reset();
  auto higher = open("max_force_n: 5\n", node, context);
  ASSERT_TRUE(higher);
  EXPECT_DOUBLE_EQ((*higher)->limits().maxForceN, 2.5) << "never above what the device says it has";
  higher->reset();
  fake.setNominalForces(0, 0);
  auto silent = open("", node, context);
  ASSERT_FALSE(silent);
  EXPECT_NE(silent.error().message.find("max_force_n"), std::string::npos) << silent.error().message;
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
