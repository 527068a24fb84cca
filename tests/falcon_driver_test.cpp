// The falcon backend through its USB seam: packets against bytes written from the
// protocol description, the firmware upload against a fake bootloader, the delta
// kinematics, homing/LEDs/buttons, and an unplug mid-run.
#include <gtest/gtest.h>

#include <fstream>

#include "drivers/falcon/falcon_device.hpp"
#include "drivers/falcon/falcon_firmware.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "tests/fake_ft232.hpp"

namespace imp {
namespace {

using namespace drivers::falcon;
using fakes::Bytes;

TEST(FalconPacket, CommandBytesFollowTheProtocol) {
  const Packet p = encodeCommand({{1, -1, 0x1234}, kLedRed, true});
  const Packet want = {'<', 0x42, 0x41, 0x41, 0x41, 0x50, 0x50, 0x50, 0x50, 0x45, 0x44, 0x43, 0x42, 0x4a, 0x41, '>'};
  EXPECT_EQ(p, want);
  auto back = decodeCommand(p);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->motor[1], -1);
  EXPECT_EQ(back->leds, kLedRed);
  EXPECT_TRUE(back->homing);
}

TEST(FalconPacket, ReplyCarriesEncodersHomingAndButtons) {
  // encoders 0x0010, -2 (0xfffe), 0x7fff; info 0x75: homed 0b111, buttons 0b0101
  const Packet bytes = {'<', 0x41, 0x42, 0x41, 0x41, 0x4f, 0x50, 0x50, 0x50, 0x50, 0x50, 0x50, 0x48, 0xb6, 0x41, '>'};
  auto r = decodeReply(bytes);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->encoder[0], 16);
  EXPECT_EQ(r->encoder[1], -2);
  EXPECT_EQ(r->encoder[2], 0x7fff);
  EXPECT_EQ(r->homed, 7);
  EXPECT_EQ(r->buttons, 5);
  EXPECT_EQ(encodeReply(*r), bytes);
  Packet bad = bytes;
  bad[3] = 0x30;  // not a nibble byte
  EXPECT_FALSE(decodeReply(bad));
}

TEST(FalconPacket, StreamReassemblesSplitPacketsAndSkipsGarbage) {
  const Packet a = encodeReply({{5, 6, 7}, 1, 0});
  Bytes stream = {'x', '<', 'A', '>'};  // noise and a truncated packet first
  stream.insert(stream.end(), a.begin(), a.end());
  ReplyStream s;
  EXPECT_FALSE(s.feed(std::span(stream).first(10)));
  auto r = s.feed(std::span(stream).subspan(10));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->encoder[2], 7);
  EXPECT_EQ(s.dropped(), 1u);
}

TEST(FalconKinematics, ForwardInvertsInverseOverTheWorkspace) {
  int checked = 0;
  for (double x = -0.03; x <= 0.0301; x += 0.015)
    for (double y = -0.03; y <= 0.0301; y += 0.015)
      for (double z = 0.10; z <= 0.1601; z += 0.015) {
        const Eigen::Vector3d p(x, y, z);
        auto theta = inverseKinematics(p);
        ASSERT_TRUE(theta) << p.transpose();
        auto back = forwardKinematics(*theta);
        ASSERT_TRUE(back) << back.error().message;
        EXPECT_LT((*back - p).norm(), 1e-9) << p.transpose();
        ++checked;
      }
  EXPECT_EQ(checked, 125);
  // Home (all encoders 0, 35 degrees) is on the axis of symmetry.
  const double h = encoderToAngle(0);
  auto home = forwardKinematics({h, h, h});
  ASSERT_TRUE(home);
  EXPECT_NEAR(home->x(), 0, 1e-9);
  EXPECT_NEAR(home->y(), 0, 1e-9);
  EXPECT_NEAR(h * 180 / 3.14159265358979, 35.0, 1e-9);
}

TEST(FalconKinematics, JacobianMatchesFiniteDifferences) {
  const Eigen::Vector3d p(0.015, -0.02, 0.12);
  const Angles theta = *inverseKinematics(p);
  auto j = jacobian(theta, p);
  ASSERT_TRUE(j);
  const double step = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Angles plus = theta, minus = theta;
    plus[static_cast<std::size_t>(i)] += step, minus[static_cast<std::size_t>(i)] -= step;
    const Eigen::Vector3d numeric = (*forwardKinematics(plus, &p) - *forwardKinematics(minus, &p)) / (2 * step);
    EXPECT_LT((j->col(i) - numeric).norm(), 1e-6 * (1 + numeric.norm())) << "column " << i;
  }
}

using fakes::FakeFt232;

Bytes firmwareBytes(std::size_t n) {
  Bytes firmware(n);
  for (std::size_t i = 0; i < n; ++i) firmware[i] = static_cast<std::uint8_t>(i * 7 + 3);
  return firmware;
}

TEST(FalconFirmware, StatusBytesAreDroppedPerUsbPacket) {
  // Two full packets and a short one in one transfer: 62 + 62 + 3 payload bytes.
  Bytes transfer;
  for (int p = 0; p < 3; ++p) {
    transfer.insert(transfer.end(), {0x31, 0x60});
    for (int i = 0; i < (p < 2 ? 62 : 3); ++i) transfer.push_back(static_cast<std::uint8_t>(p * 62 + i));
  }
  Bytes payload;
  appendFt232Payload(transfer, payload);
  ASSERT_EQ(payload.size(), 127u);
  for (std::size_t i = 0; i < payload.size(); ++i) EXPECT_EQ(payload[i], i) << i;
  payload.clear();
  appendFt232Payload(Bytes{0x31, 0x60}, payload);  // status only
  EXPECT_TRUE(payload.empty());
}

TEST(FalconFirmware, WholeUploadThroughTheChipsFraming) {
  // 1000 bytes: 16 full 62-byte chunks and a 8-byte tail, each echo cut by the fake
  // at random points, with status-only packets between and full packets joined.
  for (unsigned seed = 1; seed <= 20; ++seed) {
    FakeFt232 fake;
    fake.rng.seed(seed);
    const Bytes firmware = firmwareBytes(1000);
    auto s = uploadFirmware(fake, firmware);
    ASSERT_TRUE(s) << "seed " << seed << ": " << s.error().message;
    EXPECT_EQ(fake.uploaded, firmware);
    EXPECT_TRUE(fake.firmwareLoaded);
    EXPECT_GT(fake.statusOnlyPackets, 0) << seed;
    EXPECT_GT(fake.multiPacketTransfers, 0) << seed;
  }
  FakeFt232 fake;
  ASSERT_TRUE(uploadFirmware(fake, firmwareBytes(200)));
  using P = std::pair<std::uint8_t, std::uint16_t>;
  ASSERT_GE(fake.controls.size(), 4u);
  EXPECT_EQ(fake.controls[2], P(ftdi::kLatency, 16));
  EXPECT_EQ(fake.controls[3], P(ftdi::kBaud, 0x4138));
  const std::vector<P> tail(fake.controls.end() - 4, fake.controls.end());
  EXPECT_EQ(tail, (std::vector<P>{{ftdi::kLatency, 1}, {ftdi::kBaud, 2}, {ftdi::kReset, 1}, {ftdi::kReset, 2}}));
}

TEST(FalconFirmware, AWrongEchoNamesTheByte) {
  FakeFt232 fake;
  fake.corruptEchoAt = 130;
  auto s = uploadFirmware(fake, firmwareBytes(300));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("echo differs at byte 130"), std::string::npos) << s.error().message;
}

TEST(FalconFirmware, NoEchoTimesOutNamingTheBytes) {
  struct Deaf : FakeFt232 {
    Status write(std::span<const std::uint8_t> b) override {
      auto s = FakeFt232::write(b);
      if (uploading && b.size() > 1) fifo.clear();  // the bootloader hangs after 'A'
      return s;
    }
  } fake;
  auto s = uploadFirmware(fake, firmwareBytes(100), {.echoTimeoutMs = 30, .handshakeSliceMs = 10});
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::Timeout);
  EXPECT_NE(s.error().message.find("0 of 62 echo bytes in 30 ms at byte 0"), std::string::npos) << s.error().message;
}

struct Rig {
  DeviceRegistry registry;
  RigContext context;
  FakeFt232* fake = nullptr;  // the newest one opened
  bool preloaded = false;
  bool onBus = true;
  int opens = 0;
  int corruptFirstOpens = 0;  // how many of the next opens hand out a device that corrupts its echo
  std::vector<Command> allCommands;  // what every device opened was sent, in order
  Result<std::unique_ptr<HapticDevice>> open(const std::string& yaml) {
    registerFalcon(registry, [this](int) -> Result<std::unique_ptr<FalconUsb>> {
      ++opens;
      if (!onBus) return fail(ErrorCode::NotFound, "no Falcon (0403:cb48) on the bus");
      auto f = std::make_unique<FakeFt232>();
      f->firmwareLoaded = preloaded;
      f->commandLog = &allCommands;
      if (corruptFirstOpens > 0) --corruptFirstOpens, f->corruptEchoAt = 70;
      fake = f.get();
      return std::unique_ptr<FalconUsb>(std::move(f));
    });
    node = *config::parseYaml(yaml, "rig.yaml");
    return registry.create<HapticDevice>({"haptic", node, context});
  }
  ParamNode node;
};

TEST(FalconDevice, FirmwareKeyMissingOrUnreadableIsNamed) {
  Rig rig;
  auto none = rig.open("backend: falcon\n");
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("firmware"), std::string::npos) << none.error().message;
  Rig rig2;
  auto missing = rig2.open("backend: falcon\nfirmware: /nonexistent/novint.bin\n");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("rig.yaml:2"), std::string::npos) << missing.error().message;
  EXPECT_NE(missing.error().message.find("/nonexistent/novint.bin"), std::string::npos);
  Rig rig3;
  auto typo = rig3.open("backend: falcon\nmax_force: 3\n");
  ASSERT_FALSE(typo);
  EXPECT_NE(typo.error().message.find("max_force"), std::string::npos);
  Rig rig4;
  auto negative = rig4.open("backend: falcon\nreconnect_ms: -1\n");
  ASSERT_FALSE(negative);
  EXPECT_NE(negative.error().message.find("rig.yaml:2: reconnect_ms"), std::string::npos) << negative.error().message;
}

TEST(FalconDevice, UploadsFirmwareHomesThenRendersForceThroughTheJacobian) {
  const std::string fw = ::testing::TempDir() + "falcon_fw.bin";
  std::ofstream(fw, std::ios::binary) << std::string(130, '\x5a');
  Rig rig;
  auto dev = rig.open("backend: falcon\nfirmware: " + fw + "\nmax_force_n: 4\n");
  ASSERT_TRUE(dev) << dev.error().message;
  EXPECT_EQ(rig.fake->uploaded.size(), 130u);
  ASSERT_TRUE((*dev)->start());
  // Not homed: red LED, homing mode, and no force whatever is asked.
  ASSERT_TRUE((*dev)->readState());
  EXPECT_EQ((*dev)->commandForce({0, 0, 3}).value(), Eigen::Vector3d::Zero());
  ASSERT_TRUE((*dev)->readState());
  EXPECT_EQ(rig.fake->commands.back().leds, kLedRed);
  EXPECT_TRUE(rig.fake->commands.back().homing);
  EXPECT_EQ(rig.fake->commands.back().motor, (std::array<std::int16_t, 3>{0, 0, 0}));
  // Homed, grip at home, button 1 held.
  rig.fake->state = {{0, 0, 0}, 7, 0x2};
  auto st = (*dev)->readState();
  ASSERT_TRUE(st);
  EXPECT_EQ(st->buttons, 0x2u);
  EXPECT_NEAR(st->T_base_tip.translation().z(), forwardKinematics({encoderToAngle(0), encoderToAngle(0), encoderToAngle(0)})->z(), 1e-9);
  auto applied = (*dev)->commandForce({0, 0, 10});  // clamped by the HAL's clampForce
  ASSERT_TRUE(applied);
  EXPECT_NEAR(applied->norm(), 4.0, 1e-12);
  ASSERT_TRUE((*dev)->readState());
  const Command& sent = rig.fake->commands.back();
  EXPECT_EQ(sent.leds, kLedGreen);
  EXPECT_TRUE(sent.homing) << "homed, the bit stays set (libnifalcon FalconFirmware.h: or the Falcon unhomes)";
  const Angles home{encoderToAngle(0), encoderToAngle(0), encoderToAngle(0)};
  const Eigen::Vector3d tau = jacobian(home, st->T_base_tip.translation())->transpose() * Eigen::Vector3d(0, 0, 4);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(sent.motor[static_cast<std::size_t>(i)], std::lround(-tau[i] * 10000)) << i;
  EXPECT_NE(sent.motor[0], 0);
}

// libnifalcon's FalconFirmware.h ("Homing Mode"): "The homing mode bit must be set in
// each input packet sent in order for the falcon to stay homed."
TEST(FalconDevice, HomingBitIsSetInEveryPacket) {
  Rig rig;
  rig.preloaded = true;
  auto dev = rig.open("backend: falcon\nreconnect_ms: 0\n");
  ASSERT_TRUE(dev) << dev.error().message;
  ASSERT_TRUE((*dev)->start());
  for (int i = 0; i < 10; ++i) ASSERT_TRUE((*dev)->readState());
  rig.fake->state = {{0, 0, 0}, 7, 0};
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE((*dev)->readState());
    (void)(*dev)->commandForce({0, 1, 2});
  }
  rig.fake->state = {{0, 0, 0}, 3, 0};  // one motor lost its index mark
  for (int i = 0; i < 5; ++i) ASSERT_TRUE((*dev)->readState());
  ASSERT_TRUE((*dev)->stop());
  ASSERT_GE(rig.allCommands.size(), 26u);
  for (std::size_t i = 0; i < rig.allCommands.size(); ++i) EXPECT_TRUE(rig.allCommands[i].homing) << "packet " << i;
  EXPECT_EQ(rig.allCommands.back().motor, (std::array<std::int16_t, 3>{0, 0, 0}));
}

// libnifalcon's FalconKinematicStamper::getForces scales the three torques together
// when one is over its limit, "to avoid saturation of a motor changing the ratio of
// torques and thus the force direction". 8 N along x at the home position needs more
// than 4095 counts on a motor with libnifalcon's 10000 counts per N m.
TEST(FalconDevice, SaturatedMotorsKeepTheForceDirection) {
  Rig rig;
  rig.preloaded = true;
  auto dev = rig.open("backend: falcon\nmax_force_n: 8\n");
  ASSERT_TRUE(dev) << dev.error().message;
  ASSERT_TRUE((*dev)->start());
  rig.fake->state = {{0, 0, 0}, 7, 0};
  auto st = (*dev)->readState();
  ASSERT_TRUE(st);
  const Eigen::Vector3d want(8, 0, 0);
  auto applied = (*dev)->commandForce(want);
  ASSERT_TRUE(applied);
  ASSERT_TRUE((*dev)->readState());
  const Command& sent = rig.fake->commands.back();
  int largest = 0;
  for (std::int16_t m : sent.motor) largest = std::max(largest, std::abs(int(m)));
  EXPECT_EQ(largest, 4095) << "saturated: the largest motor at the DAC's limit";
  // The force those counts make: tau = -counts / gain, F = J^-T tau.
  const Angles home{encoderToAngle(0), encoderToAngle(0), encoderToAngle(0)};
  const Eigen::Matrix3d j = *jacobian(home, st->T_base_tip.translation());
  const Eigen::Vector3d tau(-sent.motor[0] / 1e4, -sent.motor[1] / 1e4, -sent.motor[2] / 1e4);
  const Eigen::Vector3d made = j.transpose().inverse() * tau;
  EXPECT_GT(made.normalized().dot(want.normalized()), 1 - 1e-6) << made.transpose();
  EXPECT_LT(made.norm(), 8.0);
  EXPECT_LT((*applied - made).norm(), 1e-3 * made.norm()) << "what is reported applied is what the motors make";
  EXPECT_GT(applied->x(), 0.0);
  EXPECT_NEAR(applied->normalized().dot(want.normalized()), 1.0, 1e-12);
}

TEST(FalconDevice, AFailedUploadIsRetriedWithTheDeviceOpenedAgain) {
  const std::string fw = ::testing::TempDir() + "falcon_fw_retry.bin";
  std::ofstream(fw, std::ios::binary) << std::string(200, '\x33');
  Rig rig;
  rig.corruptFirstOpens = 2;  // libnifalcon's tool retries 10 times, reopening between
  auto dev = rig.open("backend: falcon\nfirmware: " + fw + "\n");
  ASSERT_TRUE(dev) << dev.error().message;
  EXPECT_EQ(rig.opens, 3);
  EXPECT_EQ(rig.fake->uploaded.size(), 200u);
  EXPECT_TRUE(rig.fake->firmwareLoaded);

  Rig hopeless;
  hopeless.corruptFirstOpens = 100;
  auto none = hopeless.open("backend: falcon\nfirmware: " + fw + "\n");
  ASSERT_FALSE(none);
  EXPECT_EQ(hopeless.opens, kFirmwareAttempts);
  EXPECT_NE(none.error().message.find("failed 10 times"), std::string::npos) << none.error().message;
  EXPECT_NE(none.error().message.find("echo differs at byte 70"), std::string::npos) << none.error().message;
  EXPECT_NE(none.error().message.find("rig.yaml"), std::string::npos) << none.error().message;
}

TEST(FalconDevice, UnplugMidRunIsDisconnectedUntilReplugThenItHomesAgain) {
  const std::string fw = ::testing::TempDir() + "falcon_fw_replug.bin";
  std::ofstream(fw, std::ios::binary) << std::string(130, '\x5a');
  Rig rig;
  auto dev = rig.open("backend: falcon\nfirmware: " + fw + "\nreconnect_ms: 0\n");
  ASSERT_TRUE(dev) << dev.error().message;
  auto* falcon = dynamic_cast<FalconDevice*>(dev->get());
  ASSERT_NE(falcon, nullptr);
  ASSERT_TRUE((*dev)->start());
  rig.fake->state = {{0, 0, 0}, 7, 0};
  ASSERT_TRUE((*dev)->readState());
  EXPECT_GT((*dev)->commandForce({0, 0, 3}).value().norm(), 0.0);

  rig.fake->unplugged = true;
  rig.onBus = false;
  auto st = (*dev)->readState();
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Disconnected);
  EXPECT_NE(st.error().message.find("haptic"), std::string::npos) << st.error().message;
  EXPECT_EQ((*dev)->commandForce({1, 0, 0}).error().code, ErrorCode::Disconnected);
  EXPECT_EQ((*dev)->readState().error().code, ErrorCode::Disconnected) << "not on the bus yet";
  EXPECT_NE((*dev)->describe().find("disconnected"), std::string::npos) << (*dev)->describe();

  // Plugged in again after a power cycle: no firmware, encoders not homed.
  rig.onBus = true;
  st = (*dev)->readState();
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_EQ(rig.opens, 3) << "at start, once while unplugged, once back";
  EXPECT_EQ(rig.fake->uploaded.size(), 130u) << "the firmware uploaded again";
  EXPECT_EQ(falcon->reconnects(), 1);
  EXPECT_EQ((*dev)->commandForce({0, 0, 3}).value(), Eigen::Vector3d::Zero()) << "no force before it homes again";
  ASSERT_TRUE((*dev)->readState());
  EXPECT_EQ(rig.fake->commands.back().leds, kLedRed);
  EXPECT_EQ(rig.fake->commands.back().motor, (std::array<std::int16_t, 3>{0, 0, 0}));
  rig.fake->state = {{0, 0, 0}, 7, 0};
  ASSERT_TRUE((*dev)->readState());
  EXPECT_GT((*dev)->commandForce({0, 0, 3}).value().norm(), 0.0);
  EXPECT_NE((*dev)->describe().find("reconnected 1 times"), std::string::npos) << (*dev)->describe();
}

TEST(FalconDevice, TheBusIsLookedAtOnlyEveryReconnectInterval) {
  Rig rig;
  rig.preloaded = true;
  auto dev = rig.open("backend: falcon\nreconnect_ms: 60000\n");
  ASSERT_TRUE(dev);
  ASSERT_TRUE((*dev)->start());
  rig.fake->unplugged = true;
  rig.onBus = false;
  EXPECT_FALSE((*dev)->readState());  // the unplug found
  EXPECT_FALSE((*dev)->readState());  // one look at the bus: nothing there
  EXPECT_EQ(rig.opens, 2);
  rig.onBus = true;
  for (int i = 0; i < 100; ++i) EXPECT_FALSE((*dev)->readState());
  EXPECT_EQ(rig.opens, 2) << "the next look is a minute later, not at every servo tick";
}

TEST(FalconDevice, FirmwareThatFallsSilentCountsAsGone) {
  Rig rig;
  rig.preloaded = true;
  auto dev = rig.open("backend: falcon\n");
  ASSERT_TRUE(dev);
  ASSERT_TRUE((*dev)->start());
  ASSERT_TRUE((*dev)->readState());
  rig.fake->firmwareLoaded = false;  // power cut: the FT232 stays, the firmware stops
  Result<HapticState> st;
  for (int i = 0; i <= kMaxSilentExchanges && (st = (*dev)->readState()); ++i) {}
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Disconnected);
  EXPECT_NE(st.error().message.find("no reply"), std::string::npos);
}

}  // namespace
}  // namespace imp
