// VHMR in the frame loop (issue 14) on the simulated haptic desk: with a capture of the
// room written as `imp capture-scene` writes it and the sim arm's joint angles as the
// haptic sample (S = 0, the frame loop publishes it until the haptic loop does), tracked
// frames are composited with the device erased; when the picture with VHMR would not
// fit the frame, the degrade policy shows plain video and tries again later.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "loop_fixture.hpp"
#include "runtime/core/calibration_io.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/ibr/scene_dataset.hpp"
#include "runtime/pipeline/haptic_to_vhmr.hpp"
#include "sim_devices/eye_renderer.hpp"
#include "test_config.hpp"
#include "tests/scratch_dir.hpp"

namespace imp::pipeline {
namespace {

// Five views of the room without the device, from the participant's side of the desk.
std::string writeCapture(const ParamNode& config) {
  const std::string dir = test::scratchDir("vhmr_loop_scene").string();
  auto calibration = calibration::readStereo(test::configPath("calibration/sim-stereo.yaml"));
  auto product = product::ProductModel::parse(config);
  auto proxy = ibr::ProxyMesh::load(test::configPath("scenes/haptic-desk-proxy.yaml"));
  EXPECT_TRUE(calibration && product && proxy);
  if (!calibration || !product || !proxy) return dir;
  auto scene = sim::Scene::build(*product, *config.find("scenario"));
  EXPECT_TRUE(scene) << scene.error().message;
  if (!scene) return dir;
  sim::EyeRenderer eye(*scene, calibration->left, sim::RenderSettings{2, 0.6, 2.0, 1.0});
  auto writer = ibr::DatasetWriter::create(dir, *calibration, *proxy, "vhmr_frame_loop_test");
  EXPECT_TRUE(writer) << writer.error().message;
  if (!writer) return dir;
  cv::RNG rng(3);
  for (int i = 0; i < 5; ++i) {
    const Eigen::Isometry3d T_board_cam = sim::lookAt({-0.12 + 0.06 * i, -0.42, 0.46}, {0.0, 0.16, 0.10});
    cv::Mat bgr(600, 800, CV_8UC3), hand(600, 800, CV_8U);
    EyeTruth truth;
    eye.render(0.0, T_board_cam, nullptr, {bgr, hand}, truth, rng);  // no arm: the device is off the desk
    ibr::CapturedView view;
    view.tracking = "stereo";
    view.T_cam_board = T_board_cam.inverse();
    EXPECT_TRUE(writer->add(view, toView(bgr, PixelFormat::Bgr8)));
  }
  EXPECT_TRUE(writer->finish());
  return dir;
}

// sim/vhmr.yaml in fast pace, the null display, `vhmr.dataset` set.
ParamNode deskConfig() {
  auto loaded = config::loadYaml(test::configPath("sim/vhmr.yaml"));
  EXPECT_TRUE(loaded) << loaded.error().message;
  if (!loaded) return {};
  ParamNode config = *loaded;
  ParamNode scenario = *config.find("scenario");
  scenario.set("pace", ParamNode::scalar("fast", "test", 0, "scenario.pace"));
  config.set("scenario", scenario);
  ParamNode rig = *config.find("rig"), devices = *rig.find("devices");
  auto display = config::parseYaml("backend: null", "test:display");
  EXPECT_TRUE(display);
  devices.set("display", *display);
  rig.set("devices", devices);
  config.set("rig", rig);
  ParamNode vhmr = *config.find("vhmr");
  vhmr.set("dataset", ParamNode::scalar(writeCapture(config), "test", 0, "vhmr.dataset"));
  config.set("vhmr", vhmr);
  return config;
}

// The haptic loop's frame (board frame, S = handle - tool) as the camouflage takes it (base
// frame, S = virtual - physical), against a hand-computed case: the base turned 90 deg about z.
TEST(HapticToVhmr, TheStylusAndSComeInTheBaseFrameWithSFlipped) {
  haptics::HapticFrame f;
  f.valid = true;
  f.jointCount = 3;
  f.jointAngles = {0.1, 0.2, 0.3};
  f.T_board_base = Eigen::Translation3d(0.4, 0.0, 0.0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  f.T_board_handle = Eigen::Isometry3d(Eigen::Translation3d(0.4, 0.1, 0.05));
  f.separation = Eigen::Vector3d(0.0, 0.01, 0.0);  // the hand 1 cm further along board y than the tool
  const vhmr::HapticSample s = sampleFromHapticFrame(f);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.jointCount, 3);
  EXPECT_DOUBLE_EQ(s.jointAngles[2], 0.3);
  // Base x is board y after the 90 deg turn: the handle at board (0.4, 0.1) is base (0.1, 0).
  EXPECT_NEAR((s.T_base_tool.translation() - Eigen::Vector3d(0.1, 0.0, 0.05)).norm(), 0, 1e-12);
  // The tool is 1 cm short of the hand along board y, i.e. -1 cm along base x.
  EXPECT_NEAR((s.separation - Eigen::Vector3d(-0.01, 0.0, 0.0)).norm(), 0, 1e-12);
  EXPECT_NEAR((s.T_base_virtualTool().translation() - Eigen::Vector3d(0.09, 0.0, 0.05)).norm(), 0, 1e-12);
}

TEST(VhmrFrameLoop, TrackedFramesAreCompositedWithTheDeviceErased) {
  test::LoopFixture f(deskConfig());
  ASSERT_TRUE(f.rig);
  ASSERT_TRUE(f.options.stages.vhmr);
  f.options.limits.degrade = false;  // llvmpipe's IBR is slower than a frame: judged below
  auto stats = f.run(8);
  ASSERT_TRUE(stats) << stats.error().message;
  EXPECT_EQ(stats->frames, 8u);
  EXPECT_NE(stats->renderer.find("EGL"), std::string::npos) << stats->renderer;
  EXPECT_GE(stats->vhmrFrames, 6u) << "every tracked frame";
  // No prototype, so no hand stage: the camouflage segments the hand on the stylus itself.
  EXPECT_EQ(stats->vhmrHandFrames, stats->vhmrFrames);
  EXPECT_EQ(stats->degraded.vhmrOff, 0u);
  EXPECT_NE(stats->toJson().find("\"vhmr_frames\": "), std::string::npos);
}

// `vision` on a desk without a prototype keys the camouflage's mask H alone; without
// `vhmr` it would have nothing to do, and asks for the prototype.
TEST(VhmrFrameLoop, VisionWithoutAPrototypeKeysTheHandOfTheCamouflage) {
  ParamNode config = deskConfig();
  auto glove = config::parseYaml("segmentation: {key_hsi: [0.33, 0.5, 0.3], weights: [0.002, 0.04, 0.03], threshold: 0.3}",
                                 "test:vision");
  ASSERT_TRUE(glove);
  config.set("vision", *glove);
  auto product = pipeline::loadProduct(config);
  ASSERT_TRUE(product) << product.error().message;
  LoopOptions options;
  auto configured = pipeline::configureStages(config, *product, options);
  ASSERT_TRUE(configured) << configured.error().message;
  EXPECT_FALSE(options.stages.hand) << "nothing to point at";
  EXPECT_DOUBLE_EQ(options.stages.handKey.hue, 0.33);
  ParamNode noVhmr = ParamNode::map("test", 0, "");
  for (const auto& [key, value] : config.members())
    if (key != "vhmr") noVhmr.add(key, value);
  auto noDesk = pipeline::configureStages(noVhmr, *product, options);
  ASSERT_FALSE(noDesk);
  EXPECT_NE(noDesk.error().message.find("prototype"), std::string::npos) << noDesk.error().message;
}

TEST(VhmrFrameLoop, APictureThatWouldOverrunIsPlainVideo) {
  test::LoopFixture f(deskConfig());
  ASSERT_TRUE(f.rig);
  f.options.limits.budgetMs = 300;
  // VHMR made to cost 800 ms: after one such frame its estimate no longer fits the budget,
  // and decaying 5 % a frame it is not tried again for 20 frames.
  f.options.hooks.stageHook = [](const char* stage) {
    if (std::string_view(stage) == "vhmr") std::this_thread::sleep_for(std::chrono::milliseconds(800));
  };
  auto stats = f.run(12);  // the degraded tracker may take a few frames to find the board
  ASSERT_TRUE(stats) << stats.error().message;
  EXPECT_EQ(stats->frames, 12u) << "frames go on";
  EXPECT_EQ(stats->vhmrFrames, 1u) << "the first tracked one, before its cost was known";
  EXPECT_GE(stats->degraded.vhmrOff, 4u) << "then plain video";
  EXPECT_NE(stats->toJson().find("\"vhmr_off\": "), std::string::npos);
}

}  // namespace
}  // namespace imp::pipeline
