// The hand pipeline on the simulated rig: segmentation, fingertip, ray casting and
// the glove switch/knob events, end to end against the scenario and its ground truth.
#include <gtest/gtest.h>

#include <algorithm>

#include "hal/ground_truth.hpp"
#include "runtime/calibration/color_calibration.hpp"
#include "runtime/calibration/color_calibration_live.hpp"
#include "runtime/interaction/hand_stage.hpp"
#include "runtime/interaction/interaction.hpp"
#include "sim_devices/register_cameras.hpp"
#include "sim_devices/register_inputs.hpp"
#include "test_config.hpp"
#include "runtime/bench/truth_pose_source.hpp"

namespace imp::interaction {
namespace {

struct SimRig {
  RigContext context;
  std::unique_ptr<StereoCamera> camera;
  std::unique_ptr<Switch> glove;
  std::unique_ptr<Encoder> knob;
};

Result<SimRig> openRig(const ParamNode& config) {
  DeviceRegistry registry;
  sim::registerSimCameras(registry);
  sim::registerSimInputs(registry);
  SimRig rig;
  auto devices = config.atPath({"rig", "devices"});
  if (!devices) return std::unexpected(devices.error());
  auto camera = registry.create<StereoCamera>({"camera", *(*devices)->at("camera").value(), test::withRunConfig(rig.context, config)});
  if (!camera) return std::unexpected(camera.error());
  auto glove = registry.create<Switch>({"switch", *(*devices)->at("switch").value(), test::withRunConfig(rig.context, config)});
  if (!glove) return std::unexpected(glove.error());
  auto knob = registry.create<Encoder>({"encoder", *(*devices)->at("encoder").value(), test::withRunConfig(rig.context, config)});
  if (!knob) return std::unexpected(knob.error());
  rig.camera = std::move(*camera);
  rig.glove = std::move(*glove);
  rig.knob = std::move(*knob);
  return rig;
}

struct Observed {
  std::vector<InteractionEvent> events;
  std::vector<std::string> hoveredAtPress, truthAtPress;
  std::vector<double> tipErrorPx;  // left eye, frames where the truth shows the tip
  std::vector<double> tip3dErrorM;
  int framesCompared = 0, hoverAgrees = 0;
  InteractionStats stats;
};

Observed runScenario(const ParamNode& config, int frames) {
  Observed o;
  auto rig = openRig(config);
  EXPECT_TRUE(rig) << (rig ? "" : rig.error().message);
  if (!rig) return o;
  auto model = product::Prototype::parse(*config.at("prototype").value());
  EXPECT_TRUE(model);
  auto settings = HandSettings::parse(*config.at("vision").value());
  EXPECT_TRUE(settings) << (settings ? "" : settings.error().message);
  if (!model || !settings) return o;
  bench::TruthPoseSource poses;
  HandStage hand(*settings, *model, rig->camera->calibration(), poses);
  Interaction interaction(*model, rig->knob->info().countsPerRevolution);
  EXPECT_TRUE(rig->glove->start());
  EXPECT_TRUE(rig->knob->start());
  EXPECT_TRUE(rig->camera->start());
  std::vector<SwitchEvent> switchEvents;
  std::vector<EncoderEvent> encoderEvents;
  for (int i = 0; i < frames; ++i) {
    auto lease = rig->camera->acquire(1'000'000'000);
    EXPECT_TRUE(lease);
    if (!lease) break;
    const StereoFrame& frame = **lease;
    auto out = hand.process(frame);
    EXPECT_TRUE(out);
    if (!out) break;
    const HandOutput& h = out->get();
    interaction.setHovered(h.hit.control);
    const FrameTruth& truth = *frame.truth;
    if (truth.left.fingertipInView && h.eyes[0].tip.found)
      o.tipErrorPx.push_back((h.eyes[0].tip.px - truth.left.fingertipPx).norm());
    if (h.tip3dFound && truth.left.fingertipInView && truth.right.fingertipInView)
      o.tip3dErrorM.push_back((h.tipLeftCam - truth.left.T_cam_board * truth.fingertipBoard).norm());
    ++o.framesCompared;
    o.hoverAgrees += (h.hit.control ? h.hit.control->id : std::string()) == truth.hoveredControl;
    switchEvents.clear();
    encoderEvents.clear();
    (void)rig->glove->poll(switchEvents);
    (void)rig->knob->poll(encoderEvents);
    for (const SwitchEvent& e : switchEvents) {
      if (e.pressed) {
        o.hoveredAtPress.push_back(h.hit.control ? h.hit.control->id : "");
        o.truthAtPress.push_back(truth.hoveredControl);
      }
      interaction.onSwitch(e);
    }
    for (const EncoderEvent& e : encoderEvents) interaction.onEncoder(e);
    InteractionEvent ev;
    while (interaction.events().tryPop(ev)) o.events.push_back(ev);
  }
  o.stats = interaction.stats();
  return o;
}

double p95(std::vector<double> v) {
  if (v.empty()) return 1e9;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(0.95 * (v.size() - 1))];
}

TEST(HandOnSimRig, EachScriptedPressGivesTheRightButtonEventAndNothingSpurious) {
  const Observed o = runScenario(test::loadDefaultConfig(), 195);
  std::vector<std::string> seen;
  for (const InteractionEvent& e : o.events) {
    if (e.type == InteractionEvent::Type::KnobRotated) continue;
    seen.push_back(std::string(toString(e.type)) + ":" + std::string(e.id()));
  }
  const std::vector<std::string> expected = {
      "button_pressed:power",      "button_released:power",      "button_pressed:timer_plus",
      "button_released:timer_plus", "button_pressed:timer_plus", "button_released:timer_plus",
      "button_pressed:temp_70",    "button_released:temp_70"};
  EXPECT_EQ(seen, expected);
  EXPECT_EQ(o.hoveredAtPress, o.truthAtPress);  // the ray agrees with the ground truth when it matters
  EXPECT_EQ(o.hoveredAtPress, (std::vector<std::string>{"power", "timer_plus", "timer_plus", "temp_70"}));
  EXPECT_EQ(o.stats.pressesWithoutControl, 0u);
  EXPECT_EQ(o.stats.queueFull, 0u);
  for (std::size_t i = 0; i < o.events.size(); ++i) EXPECT_EQ(o.events[i].sequence, i + 1);
  // The knob: 24 counts at 4 per detent = 6 detents of 15 degrees.
  std::vector<double> angles;
  for (const InteractionEvent& e : o.events)
    if (e.type == InteractionEvent::Type::KnobRotated) angles.push_back(e.angleRad * 180 / M_PI);
  ASSERT_EQ(angles.size(), 6u);
  EXPECT_NEAR(angles.back(), 90, 1e-9);
  const double tipP95 = p95(o.tipErrorPx);
  std::printf("fingertip error p95 %.2f px over %zu frames; hovered control agrees with truth on %d/%d frames\n",
              tipP95, o.tipErrorPx.size(), o.hoverAgrees, o.framesCompared);
  EXPECT_GT(o.tipErrorPx.size(), 100u);
  // The welcome extra: both tips triangulated. Depth from a 64 mm baseline at ~0.45 m
  // turns a pixel of disparity into ~6 mm, so this is centimetre-grade.
  std::vector<double> e3 = o.tip3dErrorM;
  std::sort(e3.begin(), e3.end());
  ASSERT_GT(e3.size(), 100u);
  std::printf("3-D fingertip error median %.1f mm, p95 %.1f mm\n", e3[e3.size() / 2] * 1e3, e3[e3.size() * 95 / 100] * 1e3);
  EXPECT_LT(e3[e3.size() / 2], 0.015);
  EXPECT_LT(tipP95, 3.0);  // the issue's target (accuracy, not time: safe on a busy machine)
  EXPECT_GT(o.hoverAgrees, o.framesCompared * 8 / 10);
}

// Every button of the hot mixer, pressed once in turn by a generated scenario.
TEST(HandOnSimRig, EveryButtonOfTheHotMixerPressedOnce) {
  const ParamNode base = test::loadDefaultConfig();
  auto model = product::Prototype::parse(*base.at("prototype").value());
  ASSERT_TRUE(model);
  std::string tips = "    - {t: 0.0, position: [0.100, -0.160, 0.080]}\n", presses;
  std::vector<std::string> buttons;
  double t = 0.5;
  char line[160];
  for (const product::Control& c : model->controls) {
    if (c.kind != product::Control::Kind::Button) continue;
    buttons.push_back(c.id);
    for (auto [dt, z] : {std::pair{-0.25, 0.02}, std::pair{0.0, 0.002}, std::pair{0.25, 0.02}}) {
      std::snprintf(line, sizeof line, "    - {t: %.2f, position: [%.4f, %.4f, %.3f]}\n", t + dt, c.center.x(),
                    c.center.y(), z);
      tips += line;
    }
    std::snprintf(line, sizeof line, "    - {at: %.2f, hold: 0.10}\n", t);
    presses += line;
    t += 0.6;
  }
  const std::string scenario = "pace: fast\nseed: 7\ndesk_color_rgb: [96, 84, 72]\n"
                               "head:\n  keyframes:\n"
                               "    - {t: 0.0, position: [0.00, -0.38, 0.50], look_at: [0.0, 0.05, 0.08]}\n"
                               "    - {t: 10.0, position: [0.03, -0.37, 0.49], look_at: [0.0, 0.05, 0.08]}\n"
                               "hand:\n  color_rgb: [40, 170, 70]\n  pointing: [-0.50, 0.75, -0.40]\n  fingertip:\n" +
                               tips + "switch:\n  presses:\n" + presses;
  ParamNode config = test::withSection(base, "scenario", scenario);
  config = test::withSection(config, "rig", R"(
devices:
  camera: {backend: sim, calibration: )" + test::configPath("calibration/sim-stereo.yaml") +
                                                R"(, supersample: 1, noise_sigma: 2.0, blur_sigma: 0.6}
  switch: {backend: sim, debounce_ms: 5}
  encoder: {backend: sim, counts_per_revolution: 96}
)");
  const Observed o = runScenario(config, static_cast<int>(t * 30) + 5);
  std::vector<std::string> pressed, released;
  for (const InteractionEvent& e : o.events) {
    if (e.type == InteractionEvent::Type::ButtonPressed) pressed.emplace_back(e.id());
    if (e.type == InteractionEvent::Type::ButtonReleased) released.emplace_back(e.id());
  }
  EXPECT_EQ(pressed, buttons);
  EXPECT_EQ(released, buttons);
  EXPECT_EQ(o.hoveredAtPress, o.truthAtPress);
  EXPECT_EQ(o.stats.pressesWithoutControl, 0u);
}

TEST(HandOnSimRig, SegmentationMatchesTheTrueHandMask) {
  auto rig = openRig(test::loadDefaultConfig());
  ASSERT_TRUE(rig) << rig.error().message;
  auto settings = HandSettings::parse(*test::loadDefaultConfig().at("vision").value());
  ASSERT_TRUE(settings);
  const vision::HsiSegmenter seg(settings->segmentation);
  ASSERT_TRUE(rig->camera->start());
  std::vector<std::uint8_t> mask(800 * 600), reference(800 * 600);
  std::uint64_t hand = 0, hit = 0, background = 0, falsePositive = 0;
  for (int i = 0; i < 150; ++i) {
    auto lease = rig->camera->acquire(1'000'000'000);
    ASSERT_TRUE(lease);
    if (i % 25 != 0) continue;
    const StereoFrame& f = **lease;
    for (int eye = 0; eye < 2; ++eye) {
      const ImageView& img = eye == 0 ? f.left : f.right;
      const ImageView& truth = eye == 0 ? f.truth->left.handMask : f.truth->right.handMask;
      const ImageView m{800, 600, 800, PixelFormat::Gray8, mask.data()};
      ASSERT_TRUE(seg.segment(img, m));
      ASSERT_TRUE(seg.segmentReference(img, {800, 600, 800, PixelFormat::Gray8, reference.data()}));
      ASSERT_EQ(mask, reference) << "frame " << i << " eye " << eye;  // bit for bit on real frames too
      for (int y = 0; y < 600; ++y)
        for (int x = 0; x < 800; ++x) {
          const bool t = truth.row(y)[x] != 0, s = m.row(y)[x] != 0;
          hand += t;
          hit += t && s;
          background += !t;
          falsePositive += !t && s;
        }
    }
  }
  ASSERT_GT(hand, 1000u);
  const double hitRate = double(hit) / hand, fpRate = double(falsePositive) / background;
  std::printf("hand pixels found %.4f, background marked as hand %.6f\n", hitRate, fpRate);
  EXPECT_GT(hitRate, 0.95);
  EXPECT_LT(fpRate, 0.001);
}

// `imp calibrate color` without the user: the true hand mask of two sim frames is
// the marked glove; the estimate must find the glove and leave the scene alone on
// other frames, and land near the key colour the scenario renders.
TEST(HandOnSimRig, ColourCalibrationFromMarkedFramesSegmentsOtherFrames) {
  auto rig = openRig(test::loadDefaultConfig());
  ASSERT_TRUE(rig) << rig.error().message;
  ASSERT_TRUE(rig->camera->start());
  calibration::ColorSample sample, check;
  for (int i = 0; i < 100; ++i) {
    auto lease = rig->camera->acquire(1'000'000'000);
    ASSERT_TRUE(lease);
    if (i != 10 && i != 60 && i != 95) continue;
    ASSERT_TRUE((i == 95 ? check : sample).add((*lease)->left, (*lease)->truth->left.handMask));
  }
  auto result = calibration::calibrateColor(sample);
  ASSERT_TRUE(result) << result.error().message;
  const vision::KeyColorParams& p = result->params;
  std::printf("calibrated H %.4f S %.3f I %.3f  kh %.5f ks %.5f ki %.5f  hit %.4f fp %.6f (%d shrink steps)\n", p.hue,
              p.saturation, p.intensity, p.kh, p.ks, p.ki, result->hitRate, result->falsePositiveRate,
              result->shrinkSteps);
  const vision::Hsi glove = vision::rgbToHsi(40, 170, 70);
  EXPECT_LT(vision::hueDistance(p.hue, glove.h), 0.01);
  EXPECT_NEAR(p.saturation, glove.s, 0.05);
  EXPECT_GT(result->hitRate, 0.95);
  EXPECT_LT(result->falsePositiveRate, 0.001);
  // A frame it did not see.
  std::size_t hits = 0, fp = 0;
  for (std::size_t i = 0; i < check.glove.size(); i += 3)
    hits += vision::isKeyReference(check.glove[i], check.glove[i + 1], check.glove[i + 2], p);
  for (std::size_t i = 0; i < check.background.size(); i += 3)
    fp += vision::isKeyReference(check.background[i], check.background[i + 1], check.background[i + 2], p);
  EXPECT_GT(double(hits) / (check.glove.size() / 3), 0.95);
  EXPECT_LT(double(fp) / (check.background.size() / 3), 0.001);
}

TEST(ColourCalibration, TooFewGlovePixelsIsAnError) {
  calibration::ColorSample sample;
  sample.glove = {40, 170, 70};
  auto r = calibration::calibrateColor(sample);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("fewer than 50"), std::string::npos);
}

// ---- `imp calibrate color --live` without its window ------------------------

TEST(LiveColourCalibration, TrackbarsRoundTripWithinAStep) {
  for (double k : {1e-5, 3e-4, 0.002, 0.04, 1.0}) {
    const double back = calibration::trackbarToWeight(calibration::weightToTrackbar(k));
    EXPECT_NEAR(std::log(back / k), 0, std::log(1e5) / calibration::kTrackbarSteps) << k;  // half a step, log scale
  }
  EXPECT_EQ(calibration::weightToTrackbar(1e-9), 0);  // clamped to the bar
  EXPECT_EQ(calibration::weightToTrackbar(5.0), calibration::kTrackbarSteps);
  EXPECT_DOUBLE_EQ(calibration::trackbarToThreshold(300), 0.3);
  EXPECT_DOUBLE_EQ(calibration::trackbarToThreshold(0), 0.001);  // t = 0 would mark every pixel
  const vision::KeyColorParams p;
  const vision::KeyColorParams q = calibration::fromTrackbars(p, calibration::toTrackbars(p));
  EXPECT_EQ(q.hue, p.hue);  // the key colour is not on a bar
  EXPECT_NEAR(q.kh / p.kh, 1, 0.01);
  EXPECT_NEAR(q.threshold, p.threshold, 1e-9);
}

TEST(LiveColourCalibration, RectangleMaskHasGloveBandAndScene) {
  std::vector<std::uint8_t> px(40 * 30, 7);
  const ImageView mask{40, 30, 40, PixelFormat::Gray8, px.data()};
  calibration::markRectangle(mask, {10, 10, 8, 6});
  EXPECT_EQ(px[12 * 40 + 12], 255);  // inside
  EXPECT_EQ(px[8 * 40 + 7], 64);     // the band around it: neither glove nor scene
  EXPECT_EQ(px[2 * 40 + 2], 0);      // the scene
  EXPECT_EQ(std::count(px.begin(), px.end(), 255), 8 * 6);
  EXPECT_TRUE(calibration::checkRect({10, 10, 8, 6}, 40, 30));
  auto outside = calibration::checkRect({35, 10, 8, 6}, 40, 30);
  ASSERT_FALSE(outside);
  EXPECT_NE(outside.error().message.find("not inside the 40x30 image"), std::string::npos) << outside.error().message;
}

// A sim frame, the rectangle on glove pixels (from the true hand mask), the keys as
// the preview window would pass them.
TEST(LiveColourCalibration, SpaceSamplesTheRectangleSSavesQQuits) {
  auto rig = openRig(test::loadDefaultConfig());
  ASSERT_TRUE(rig) << rig.error().message;
  ASSERT_TRUE(rig->camera->start());
  auto lease = rig->camera->acquire(1'000'000'000);
  ASSERT_TRUE(lease);
  for (int i = 0; i < 20; ++i) lease = rig->camera->acquire(1'000'000'000);  // the hand well in view
  ASSERT_TRUE(lease);
  const ImageView& frame = (*lease)->left;
  const ImageView& truth = (*lease)->truth->left.handMask;
  calibration::PixelRect rect{-1, -1, 10, 10};
  for (int y = 0; y + 10 <= truth.height && rect.x < 0; y += 2)
    for (int x = 0; x + 10 <= truth.width && rect.x < 0; x += 2) {
      bool all = true;
      for (int dy = 0; dy < 10 && all; ++dy)
        for (int dx = 0; dx < 10 && all; ++dx) all = truth.row(y + dy)[x + dx] == 255;
      if (all) rect = {x, y, 10, 10};
    }
  ASSERT_GE(rect.x, 0) << "no 10x10 block of glove in the frame";
  vision::KeyColorParams wrong;  // a start far from the glove: red
  wrong.hue = 0.0;
  calibration::LiveColorCalibration session(wrong, rect);
  using Action = calibration::LiveColorCalibration::Action;
  EXPECT_EQ(session.onKey('x', frame), Action::None);
  EXPECT_NE(session.statusLine().find("space: sample"), std::string::npos);
  ASSERT_EQ(session.onKey(' ', frame), Action::Sampled) << session.statusLine();
  EXPECT_EQ(session.samples(), 1);
  EXPECT_LT(vision::hueDistance(session.params().hue, vision::rgbToHsi(40, 170, 70).h), 0.02);
  const calibration::ColorCalibrationResult e = session.evaluation();
  EXPECT_GT(e.hitRate, 0.9);
  EXPECT_LT(e.falsePositiveRate, 0.01);
  EXPECT_NE(session.statusLine().find("1 sample(s)"), std::string::npos) << session.statusLine();
  // A trackbar moves one weight; the same positions again change nothing.
  const vision::KeyColorParams estimated = session.params();
  session.onTrackbars(calibration::toTrackbars(estimated));
  EXPECT_EQ(session.params().kh, estimated.kh);
  calibration::TrackbarPositions wider = calibration::toTrackbars(estimated);
  wider.kh += 100;
  session.onTrackbars(wider);
  EXPECT_GT(session.params().kh, estimated.kh * 2);
  EXPECT_EQ(session.params().hue, estimated.hue);
  EXPECT_EQ(session.onKey('s', frame), Action::Save);
  EXPECT_EQ(session.onKey('q', frame), Action::Quit);
  EXPECT_EQ(session.onKey(27, frame), Action::Quit);  // Esc
  // A rectangle off the frame: the sample fails, says why, and the pool stays.
  calibration::LiveColorCalibration off(wrong, {790, 590, 20, 20});
  EXPECT_EQ(off.onKey(' ', frame), Action::SampleFailed);
  EXPECT_NE(off.statusLine().find("not inside"), std::string::npos) << off.statusLine();
  EXPECT_EQ(off.samples(), 0);
}

}  // namespace
}  // namespace imp::interaction
