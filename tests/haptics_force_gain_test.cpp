// The force-gain step against a simulated grip whose device makes `k` newtons per
// newton asked (k is what the step has to find, as 1/ratio): a point mass under
// gravity, held by the step's spring through that gain, a weight hung on it when the
// button is pressed. Independent of any backend: what a Falcon with a wrong
// counts_per_nm looks like through the HAL.
#include <gtest/gtest.h>

#include "runtime/haptics/force_gain.hpp"

namespace imp::haptics {
namespace {

struct SimGrip {
  double k = 1;             // newtons made per newton asked (the unknown)
  double gripKg = 0.08, loadKg = 0.2;
  bool loaded = false;
  Eigen::Vector3d p{0.0, 0.0, 0.12}, v = Eigen::Vector3d::Zero(), asked = Eigen::Vector3d::Zero();

  // 1 ms of motion under gravity, the load (once hung) and the device's force.
  void step() {
    const double m = gripKg + (loaded ? loadKg : 0);
    const Eigen::Vector3d a = (k * asked) / m - Eigen::Vector3d(0, kStandardGravity, 0);
    v += a * 1e-3;
    p += v * 1e-3;
  }
  HapticState read(std::uint32_t buttons) const {
    HapticState s;
    s.T_base_tip.translation() = p;
    s.tipVelocity = v;
    s.appliedForce = asked;
    s.buttons = buttons;
    return s;
  }
};

// Gravity along -y, the default `up` (falcon and HD frames). Runs the session to its end: the load hung at 3 s, the button pressed at 3.5 s.
ForceGainSession run(SimGrip& grip, double maxForceN = 8, bool hang = true) {
  ForceGainSettings settings;
  settings.loadN = grip.loadKg * kStandardGravity;
  settings.maxForceN = maxForceN;
  ForceGainSession session(settings);
  for (int ms = 0; ms < 20'000 && !session.finished(); ++ms) {
    const double t = ms * 1e-3;
    if (hang && t >= 3.0) grip.loaded = true;
    const std::uint32_t buttons = (t >= 3.5 && t < 3.6) ? 1u : 0u;
    grip.asked = clampForce(session.update(grip.read(buttons), t), maxForceN);  // as the HAL clamps
    grip.step();
  }
  return session;
}

TEST(ForceGain, FindsHowMuchForceTheDeviceMakesPerNewtonAsked) {
  // libnifalcon's counts_per_nm against traces suggesting 2-4x fewer: a device that
  // makes 2.5 N per N asked; and one that makes half.
  for (double k : {2.5, 0.5, 1.0}) {
    SimGrip grip;
    grip.k = k;
    ForceGainSession session = run(grip);
    ASSERT_EQ(session.phase(), ForceGainSession::Phase::Done) << k << ": " << session.failure();
    const ForceGainResult& r = *session.result();
    EXPECT_NEAR(r.ratio, 1 / k, 0.01 / k) << k;
    EXPECT_NEAR(r.unloadedN, grip.gripKg * kStandardGravity / k, 1e-3) << "the grip's own weight, asked";
    EXPECT_NEAR(r.sagM, grip.loadKg * kStandardGravity / k / 300, 2e-4) << "load / (k stiffness)";
    EXPECT_NEAR(correctedGain(10000, r), 10000 / k, 100 / k) << "counts_per_nm that makes the asked force";
    EXPECT_EQ(grip.asked, Eigen::Vector3d::Zero()) << "no force once done";
  }
}

TEST(ForceGain, AButtonWithNoLoadHungIsASetUpErrorNotAGain) {
  SimGrip grip;
  ForceGainSession session = run(grip, 8, false);
  ASSERT_EQ(session.phase(), ForceGainSession::Phase::Failed);
  EXPECT_NE(session.failure().find("was the load hung"), std::string::npos) << session.failure();
  EXPECT_FALSE(session.result());
}

TEST(ForceGain, ALoadPastTheForceLimitFails) {
  SimGrip grip;
  grip.loadKg = 2;  // 19.6 N: past a Falcon's 8 N
  ForceGainSession session = run(grip, 8);
  ASSERT_EQ(session.phase(), ForceGainSession::Phase::Failed);
  EXPECT_NE(session.failure().find("more than the device's 8 N"), std::string::npos) << session.failure();
  EXPECT_EQ(grip.asked, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace imp::haptics
