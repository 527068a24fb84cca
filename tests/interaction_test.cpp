#include <gtest/gtest.h>

#include <thread>

#include "hal/switch_debouncer.hpp"
#include "runtime/interaction/hand_stage.hpp"
#include "runtime/interaction/interaction.hpp"
#include "runtime/core/product/prototype.hpp"
#include "runtime/interaction/ray_caster.hpp"
#include "runtime/core/lens_model.hpp"
#include "test_config.hpp"

namespace imp::interaction {
namespace {

using product::Control;

product::Prototype hotMixer() {
  const ParamNode config = test::loadDefaultConfig();
  auto proto = config.at("prototype");
  EXPECT_TRUE(proto);
  auto model = product::Prototype::parse(**proto);
  EXPECT_TRUE(model) << (model ? "" : model.error().message);
  return model ? *model : product::Prototype{};
}

CameraIntrinsics simLeft() {
  CameraIntrinsics c;
  c.width = 800;
  c.height = 600;
  c.K << 560, 0, 400, 0, 560, 300, 0, 0, 1;
  c.distortion << -0.08, 0.02, 0, 0, 0;
  return c;
}

// A camera at `eye` (prototype frame) looking at `target`, image up towards +y.
Eigen::Isometry3d cameraLookingAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T_proto_cam = Eigen::Isometry3d::Identity();
  T_proto_cam.linear().col(0) = x;
  T_proto_cam.linear().col(1) = y;
  T_proto_cam.linear().col(2) = z;
  T_proto_cam.translation() = eye;
  return T_proto_cam.inverse();
}

Eigen::Vector2d pixelOf(const Eigen::Isometry3d& T_cam_proto, const Eigen::Vector3d& pProto) {
  return calibration::projectDistorted(simLeft(), T_cam_proto * pProto);
}

TEST(RayCaster, UndistortInvertsTheLensModel) {
  const CameraIntrinsics c = simLeft();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.6, 0.45, 1), Eigen::Vector3d(-0.7, 0.5, 1),
                                  Eigen::Vector3d(0.1, -0.3, 2)}) {
    const Eigen::Vector2d px = calibration::projectDistorted(c, p);
    const Eigen::Vector2d n = calibration::undistortNormalized(c, px);
    EXPECT_NEAR(n.x(), p.x() / p.z(), 1e-9);
    EXPECT_NEAR(n.y(), p.y() / p.z(), 1e-9);
  }
}

TEST(RayCaster, HitsEachControlAtItsCentreFromAnObliqueView) {
  const product::Prototype m = hotMixer();
  const RayCaster caster(m, simLeft());
  const Eigen::Isometry3d T = cameraLookingAt({0.03, -0.42, 0.38}, {0, -0.02, 0});
  for (const Control& c : m.controls) {
    const RayHit hit = caster.cast(pixelOf(T, c.center), T);
    ASSERT_NE(hit.control, nullptr) << c.id;
    EXPECT_EQ(hit.control->id, c.id);
    EXPECT_LT((hit.pointPrototype - c.center).norm(), 1e-6);
    EXPECT_GT(hit.distanceM, 0.3);
  }
}

TEST(RayCaster, MissesBetweenControlsAndOffThePanel) {
  const product::Prototype m = hotMixer();
  const RayCaster caster(m, simLeft());
  const Eigen::Isometry3d T = cameraLookingAt({0.0, -0.40, 0.40}, {0, 0, 0});
  // Between timer_minus (x = -0.060) and timer_plus (x = -0.035), 20 mm wide: the gap is 5 mm.
  EXPECT_EQ(caster.cast(pixelOf(T, {-0.0475, -0.045, 0}), T).control, nullptr);
  EXPECT_EQ(caster.cast(pixelOf(T, {0.0, 0.09, 0}), T).control, nullptr);  // the panel's far edge
  EXPECT_EQ(caster.cast({5, 5}, T).control, nullptr);                        // the top-left corner of the image
  // A camera behind the panel (looking up from below) sees nothing: hits behind it are rejected.
  const Eigen::Isometry3d below = cameraLookingAt({0.0, -0.40, 0.40}, {0, 0, 0.8});
  EXPECT_EQ(caster.cast({400, 300}, below).control, nullptr);
}

TEST(RayCaster, EdgesOfRectAndCircle) {
  const product::Prototype m = hotMixer();
  const RayCaster caster(m, simLeft());
  const Eigen::Isometry3d T = cameraLookingAt({0.0, -0.05, 0.35}, {0, -0.03, 0});
  const Control& plus = *m.find("timer_plus");  // 20 x 14 mm
  const double eps = 2e-5;
  auto at = [&](double dx, double dy) {
    const RayHit h = caster.cast(pixelOf(T, plus.center + Eigen::Vector3d(dx, dy, 0)), T);
    return h.control != nullptr ? h.control->id : std::string("-");
  };
  EXPECT_EQ(at(0.010 - eps, 0), "timer_plus");
  EXPECT_EQ(at(0.010 + eps, 0), "-");
  EXPECT_EQ(at(0, 0.007 - eps), "timer_plus");
  EXPECT_EQ(at(0, -0.007 - eps), "-");
  EXPECT_EQ(at(0.010 - eps, 0.007 - eps), "timer_plus");  // the corner
  const Control& power = *m.find("power");            // circle, 22 mm across
  const double r = 0.011 / std::sqrt(2.0);
  auto atPower = [&](double dx, double dy) {
    const RayHit h = caster.cast(pixelOf(T, power.center + Eigen::Vector3d(dx, dy, 0)), T);
    return h.control != nullptr ? h.control->id : std::string("-");
  };
  EXPECT_EQ(atPower(r - eps, r - eps), "power");
  EXPECT_EQ(atPower(r + eps, r + eps), "-");  // inside the bounding square, outside the circle
}

TEST(Triangulation, RecoversAPointSeenByBothEyes) {
  StereoCalibration c;
  c.left = simLeft();
  c.right = simLeft();
  c.right.K(0, 2) = 398;
  c.R = Eigen::AngleAxisd(-2 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  c.T = Eigen::Vector3d(-0.064, 0, 0);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.05, -0.02, 0.45), Eigen::Vector3d(-0.15, 0.1, 0.3)}) {
    const Eigen::Vector2d l = calibration::projectDistorted(c.left, p), r = calibration::projectDistorted(c.right, c.R * p + c.T);
    auto q = triangulate(c, l, r);
    ASSERT_TRUE(q);
    EXPECT_LT((*q - p).norm(), 1e-7);
  }
  // Rays that diverge (a right pixel far to the right of the left one) meet behind the cameras.
  EXPECT_FALSE(triangulate(c, {100, 300}, {700, 300}));
}

// ---- events -----------------------------------------------------------------

std::vector<InteractionEvent> drain(Interaction& in) {
  std::vector<InteractionEvent> out;
  InteractionEvent e;
  while (in.events().tryPop(e)) out.push_back(e);
  return out;
}

SwitchEvent sw(double t, bool pressed) { return SwitchEvent{secondsToNs(t), pressed, 0}; }

TEST(Interaction, PressAndReleaseGoToTheEnabledButton) {
  const product::Prototype m = hotMixer();
  Interaction in(m, 96);
  in.setHovered(m.find("power"));
  in.onSwitch(sw(1.0, true));
  in.setHovered(m.find("turbo"));  // the finger slides while held: the release still goes to power
  in.onSwitch(sw(1.2, false));
  const auto events = drain(in);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].type, InteractionEvent::Type::ButtonPressed);
  EXPECT_EQ(events[0].id(), "power");
  EXPECT_EQ(events[0].timestamp, secondsToNs(1.0));
  EXPECT_EQ(events[0].sequence, 1u);
  EXPECT_EQ(events[1].type, InteractionEvent::Type::ButtonReleased);
  EXPECT_EQ(events[1].id(), "power");
  EXPECT_EQ(events[1].sequence, 2u);
}

TEST(Interaction, PressWithNoEnabledButtonIsNotSent) {
  const product::Prototype m = hotMixer();
  Interaction in(m, 96);
  in.setHovered(nullptr);
  in.onSwitch(sw(1.0, true));
  in.setHovered(m.find("power"));
  in.onSwitch(sw(1.1, false));  // its release is not sent either
  in.setHovered(m.find("speed"));  // pointing at the knob does not enable a press
  in.onSwitch(sw(2.0, true));
  in.onSwitch(sw(2.1, false));
  EXPECT_TRUE(drain(in).empty());
  EXPECT_EQ(in.stats().pressesWithoutControl, 2u);
  EXPECT_EQ(in.stats().sent, 0u);
}

TEST(Interaction, SwitchBounceDoesNotDoublePress) {
  const product::Prototype m = hotMixer();
  Interaction in(m, 96);
  in.setHovered(m.find("temp_70"));
  // What a backend without debouncing might deliver: repeated edges in one state.
  for (const SwitchEvent& e : {sw(1.000, true), sw(1.001, true), sw(1.002, true), sw(1.2, false), sw(1.201, false)})
    in.onSwitch(e);
  // And what the HAL's debouncer delivers for a bouncing contact: one edge each way.
  SwitchDebouncer debouncer(secondsToNs(0.005));
  std::vector<SwitchEvent> debounced;
  for (auto [t, level] : std::initializer_list<std::pair<double, bool>>{
           {2.000, true}, {2.001, false}, {2.002, true}, {2.003, false}, {2.004, true}, {2.3, false}, {2.301, true}, {2.302, false}})
    if (auto e = debouncer.onRawEdge(secondsToNs(t), level)) debounced.push_back(*e);
  if (auto e = debouncer.settle(secondsToNs(2.4))) debounced.push_back(*e);
  for (const SwitchEvent& e : debounced) in.onSwitch(e);
  const auto events = drain(in);
  ASSERT_EQ(events.size(), 4u);
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].type, i % 2 == 0 ? InteractionEvent::Type::ButtonPressed : InteractionEvent::Type::ButtonReleased);
    EXPECT_EQ(events[i].id(), "temp_70");
    EXPECT_EQ(events[i].sequence, i + 1);
  }
  EXPECT_EQ(in.stats().duplicateEdges, 3u);
}

EncoderEvent turn(int delta) { return EncoderEvent{0, delta, 0, 0, 0}; }

TEST(Interaction, KnobQuantisesToDetentsClampsAtItsStopsAndIgnoresCounterWrap) {
  const product::Prototype m = hotMixer();  // speed: 4 counts per detent, 0..300 degrees
  Interaction in(m, 96);                // 3.75 degrees per count, 15 per detent
  in.onEncoder(turn(3));                // less than a detent: no event
  EXPECT_TRUE(drain(in).empty());
  in.onEncoder(turn(1));
  auto ev = drain(in);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].type, InteractionEvent::Type::KnobRotated);
  EXPECT_EQ(ev[0].id(), "speed");
  EXPECT_NEAR(ev[0].angleRad * 180 / M_PI, 15, 1e-9);
  // Two whole encoder revolutions: past 360 degrees of counts the knob stops at 300.
  for (int i = 0; i < 48; ++i) in.onEncoder(turn(4));
  ev = drain(in);
  ASSERT_FALSE(ev.empty());
  EXPECT_NEAR(ev.back().angleRad * 180 / M_PI, 300, 1e-9);
  EXPECT_EQ(ev.size(), 19u);  // 30 .. 300 in 15 degree steps, then nothing at the stop
  // Back off the stop: the first detent back answers at once (no wound-up counts).
  in.onEncoder(turn(-4));
  ev = drain(in);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_NEAR(ev[0].angleRad * 180 / M_PI, 285, 1e-9);
  // Below the lower stop.
  in.onEncoder(turn(-1000));
  ev = drain(in);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_NEAR(ev[0].angleRad, 0, 1e-12);
}

TEST(Interaction, EndlessKnobWrapsAroundAFullTurn) {
  auto node = config::parseYaml("controls:\n  knobs:\n    - {id: dial, center: [0, 0, 0], radius: 0.02, counts_per_detent: 2}\n",
                                "proto.yaml");
  ASSERT_TRUE(node);
  auto m = product::Prototype::parse(*node);
  ASSERT_TRUE(m) << m.error().message;
  Interaction in(*m, 24);  // 15 degrees per count, 30 per detent
  in.onEncoder(turn(22));  // 330 degrees
  in.onEncoder(turn(4));   // 390 -> 30 degrees
  auto ev = drain(in);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_NEAR(ev[0].angleRad * 180 / M_PI, 330, 1e-9);
  EXPECT_NEAR(ev[1].angleRad * 180 / M_PI, 30, 1e-9);
  in.onEncoder(turn(-2));  // 0
  in.onEncoder(turn(-2));  // -30 -> 330
  ev = drain(in);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_NEAR(ev[0].angleRad, 0, 1e-12);
  EXPECT_NEAR(ev[1].angleRad * 180 / M_PI, 330, 1e-9);
}

TEST(Interaction, QueueAcrossThreadsLosesAndDuplicatesNothing) {
  const product::Prototype m = hotMixer();
  Interaction in(m, 96, 64);
  constexpr int kPresses = 5000;
  std::vector<InteractionEvent> received;
  received.reserve(2 * kPresses);
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    InteractionEvent e;
    while (!done.load() || !in.events().empty())
      if (in.events().tryPop(e)) received.push_back(e);
  });
  in.setHovered(m.find("weigh"));
  std::uint64_t refused = 0;
  for (int i = 0; i < kPresses; ++i) {
    for (bool level : {true, false}) {
      // Wait for room rather than count a loss: the test is about the queue's ordering.
      while (in.events().size() == in.events().capacity()) std::this_thread::yield();
      in.onSwitch(SwitchEvent{i * 1000 + (level ? 0 : 500), level, 0});
    }
  }
  refused = in.stats().queueFull;
  done = true;
  consumer.join();
  EXPECT_EQ(refused, 0u);
  ASSERT_EQ(received.size(), 2u * kPresses);
  for (std::size_t i = 0; i < received.size(); ++i) {
    ASSERT_EQ(received[i].sequence, i + 1);
    ASSERT_EQ(received[i].type, i % 2 == 0 ? InteractionEvent::Type::ButtonPressed : InteractionEvent::Type::ButtonReleased);
  }
}

TEST(Interaction, AFullQueueIsCountedNotSilent) {
  const product::Prototype m = hotMixer();
  Interaction in(m, 96, 4);
  in.setHovered(m.find("knead"));
  for (int i = 0; i < 4; ++i) {
    in.onSwitch(sw(i, true));
    in.onSwitch(sw(i + 0.5, false));
  }
  EXPECT_EQ(in.stats().sent, 4u);
  EXPECT_EQ(in.stats().queueFull, 4u);
  const auto ev = drain(in);
  ASSERT_EQ(ev.size(), 4u);
  EXPECT_EQ(ev.back().sequence, 4u);  // numbers stay contiguous over what was delivered
}

}  // namespace
}  // namespace imp::interaction
