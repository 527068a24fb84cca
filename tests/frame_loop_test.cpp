// The frame loop on the simulated rig with the compositor: the stats the issue asks
// for, the degrade policy engaging when a stage is made slow, and a behaviour model
// stuck inside its step leaving the frames to run on with its last state.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "loop_fixture.hpp"
#include "runtime/core/behavior_config.hpp"
#include "runtime/behavior/fmu_behavior.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "test_config.hpp"
#include "time_scale.hpp"

namespace imp::pipeline {
namespace {

// The default sim config with the null display: frames are composited, not written.
ParamNode simConfig() {
  ParamNode config = test::loadDefaultConfig();
  ParamNode rig = *config.at("rig").value();
  ParamNode devices = *rig.at("devices").value();
  auto display = config::parseYaml("backend: null", "test:display");
  EXPECT_TRUE(display) << display.error().message;
  devices.set("display", *display);
  rig.set("devices", devices);
  config.set("rig", rig);
  return config;
}

using test::LoopFixture;

// The CPU stages' budget at 30 Hz, stretched by IMP_TEST_TIME_SCALE under the sanitizer
// presets (the code runs several times slower there): a test that counts tracked frames
// would otherwise see the degrade policy, rightly, skip detection on the late ones.
double budgetMsAt30Hz() { return 1000.0 / 30.0 * test::timeScale(); }

// simConfig() with the camera's `faults` set to `yaml`.
ParamNode withCameraFaults(const std::string& yaml) {
  ParamNode config = simConfig();
  ParamNode rig = *config.at("rig").value();
  ParamNode devices = *rig.at("devices").value();
  ParamNode camera = *devices.at("camera").value();
  auto faults = config::parseYaml(yaml, "test:faults");
  EXPECT_TRUE(faults) << faults.error().message;
  camera.set("faults", *faults);
  devices.set("camera", camera);
  rig.set("devices", devices);
  config.set("rig", rig);
  return config;
}

TEST(FrameLoop, CompositesWithOpenGlEsAndReportsTheDeadlineStats) {
  LoopFixture f(simConfig());
  ASSERT_TRUE(f.rig);
  auto stats = f.run(12);
  ASSERT_TRUE(stats) << stats.error().message;
  EXPECT_EQ(stats->frames, 12u);
  EXPECT_NE(stats->renderer.find("OpenGL ES"), std::string::npos) << stats->renderer;
  EXPECT_EQ(stats->cpuFrameMs.size(), 12u);
  EXPECT_EQ(stats->latencyMs.size(), 12u);
  EXPECT_NEAR(stats->budgetMs, 1000.0 / 30, 1e-6) << "the default budget is the camera's frame interval";
  EXPECT_EQ(stats->stageMs.at("render").size(), 12u);
  const std::string json = stats->toJson();
  for (const char* key : {"\"deadline_misses\"", "\"cpu_frame_ms\"", "\"latency_ms\"", "\"stage_ms\"", "\"frame_ms\"",
                          "\"dropped\"", "\"degraded\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  for (std::size_t i = 0; i < stats->cpuFrameMs.size(); ++i)
    EXPECT_LE(stats->cpuFrameMs[i], stats->frameMs[i]) << "the CPU stages are part of the frame";
}

TEST(FrameLoop, ASlowDetectionStageIsDegradedInsteadOfMakingFramesLate) {
  LoopFixture f(simConfig());
  ASSERT_TRUE(f.rig);
  f.options.limits.budgetMs = 20;
  int detections = 0;
  f.options.hooks.stageHook = [&detections](const char* stage) {
    if (std::string_view(stage) != "detect") return;
    ++detections;
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  };
  auto stats = f.run(60);
  ASSERT_TRUE(stats) << stats.error().message;
  EXPECT_EQ(stats->frames, 60u);
  EXPECT_GT(stats->degraded.poseReused, 30u) << "frames went on with the last pose";
  EXPECT_GT(detections, 1) << "detection is retried as its estimate decays";
  EXPECT_LT(detections, 30);
  EXPECT_LT(stats->deadlineMisses, 30u) << "only the frames that retried detection are late";

  LoopFixture undegraded(simConfig());
  undegraded.options.limits.budgetMs = 20;
  undegraded.options.limits.degrade = false;
  undegraded.options.hooks.stageHook = [](const char* stage) {
    if (std::string_view(stage) == "detect") std::this_thread::sleep_for(std::chrono::milliseconds(25));
  };
  auto late = undegraded.run(10);
  ASSERT_TRUE(late) << late.error().message;
  EXPECT_EQ(late->deadlineMisses, 10u) << "without the policy every frame waits for the slow stage";
  EXPECT_EQ(late->degraded.poseReused, 0u);
}

TEST(FrameLoop, ASlowHandStageReusesTheLastHand) {
  LoopFixture f(simConfig());
  ASSERT_TRUE(f.rig);
  f.options.limits.budgetMs = 20;
  f.options.hooks.stageHook = [](const char* stage) {
    if (std::string_view(stage) == "hand") std::this_thread::sleep_for(std::chrono::milliseconds(25));
  };
  auto stats = f.run(20);
  ASSERT_TRUE(stats) << stats.error().message;
  EXPECT_GT(stats->degraded.handReused, 10u);
  EXPECT_GT(stats->fingertipsFound, 0u);
}

// Fig. 3.1's switch when a camera is unplugged: the loop runs on with the other eye,
// tracking mono, the gone eye composited black; stereo again when it is back.
TEST(FrameLoop, OneCameraGoneLeavesTheLoopRunningMono) {
  // Frames 7..18 (t = 0.233 .. 0.6 s at 30 Hz) lack the right eye.
  LoopFixture f(withCameraFaults("{drop_eye: right, disconnect_at: 0.21, reconnect_at: 0.61}"));
  ASSERT_TRUE(f.rig);
  f.options.limits.budgetMs = budgetMsAt30Hz();
  int blackRight = 0, litRight = 0;
  f.options.hooks.onPresented = [&](const CompositedFrame& out, std::uint64_t, double t) {
    std::uint64_t sum = 0;  // the right eye's composited pixels, every 8th of each row
    for (int y = 0; y < out.right.height; y += 8)
      for (int x = 0; x < out.right.width; x += 8)
        for (int c = 0; c < 3; ++c) sum += out.right.row(y)[x * 4 + c];
    const bool gone = t > 0.21 && t < 0.61;
    if (gone && sum == 0) ++blackRight;
    if (!gone && sum > 0) ++litRight;
  };
  auto stats = f.run(30);
  ASSERT_TRUE(stats) << stats.error().message;
  EXPECT_EQ(stats->frames, 30u);
  EXPECT_EQ(stats->cameraErrors, 0u);
  EXPECT_EQ(stats->eyeMissing[0], 0u);
  EXPECT_EQ(stats->eyeMissing[1], 12u);
  EXPECT_GE(stats->trackingModes[1], 10u) << "mono from the left eye while the right is gone";
  EXPECT_GE(stats->trackingModes[0], 10u) << "stereo before and after";
  EXPECT_EQ(stats->handErrors, 0u);
  EXPECT_EQ(blackRight, 12) << "the gone eye is drawn black";
  EXPECT_EQ(litRight, 18) << "the camera image is back when the eye is";
  EXPECT_NE(stats->toJson().find("\"eye_missing\": {\"left\": 0, \"right\": 12}"), std::string::npos);
}

TEST(FrameLoop, OneCameraGoneOnTheCpuOverlayGoesOnAndIsNotRecorded) {
  LoopFixture f(withCameraFaults("{drop_eye: left, disconnect_at: 0.21, reconnect_at: 0.61}"));
  ASSERT_TRUE(f.rig);
  f.options.limits.budgetMs = budgetMsAt30Hz();
  f.options.stages.render.enabled = false;  // the CPU overlay instead of the compositor
  f.options.stages.recordDir = ::testing::TempDir() + "/imp_mono_record";
  int blackLeft = 0;
  f.options.hooks.onPresented = [&](const CompositedFrame& out, std::uint64_t, double t) {
    if (t > 0.21 && t < 0.61 && out.left.row(out.left.height / 2)[0] == 0) ++blackLeft;
  };
  auto stats = f.run(30);
  ASSERT_TRUE(stats) << stats.error().message;
  EXPECT_EQ(stats->frames, 30u);
  EXPECT_EQ(stats->eyeMissing[0], 12u);
  EXPECT_GE(stats->trackingModes[2], 10u) << "mono from the right eye";
  EXPECT_EQ(stats->recordedFrames, 18u) << "a replay needs both eyes: one-eyed frames are not recorded";
  EXPECT_EQ(blackLeft, 12);
}

TEST(FrameLoop, AStalledBehaviourModelDoesNotStallFrames) {
  // The test FMU sleeps inside fmi2DoStep for `step_delay`: its thread is stuck 5 s a step.
  const std::string fmu = std::string(IMP_BINARY_DIR) + "/fmus/faulty.fmu";
  auto node = config::parseYaml("fmu: " + fmu + "\nstep: 0.01\nevents:\n  delay: {variable: step_delay, mode: set}\n"
                                "  fail: {variable: fail_time, mode: set}\nstates:\n  count: count\n",
                                "test:behavior");
  ASSERT_TRUE(node) << node.error().message;
  auto cfg = behavior::parseBehaviorConfig(*node);
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto created = behavior::FmuBehavior::create(*cfg);
  ASSERT_TRUE(created) << created.error().message;
  std::shared_ptr<behavior::FmuBehavior> model = std::move(*created);
  ASSERT_TRUE(model->send("fail", 1e9));
  ASSERT_TRUE(model->send("delay", 5.0));
  ASSERT_TRUE(model->start());

  LoopFixture f(simConfig());
  ASSERT_TRUE(f.rig);
  f.options.behavior = model;
  const auto t0 = std::chrono::steady_clock::now();
  auto stats = f.run(20);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(stats) << stats.error().message;
  EXPECT_EQ(stats->frames, 20u);
  EXPECT_LE(model->stats().steps, 1u) << "the model hardly stepped while the frames ran";
  // Waiting for the model at each frame would take 5 s per frame: 100 s.
  EXPECT_LT(seconds, 30.0);
  model->stop();
}

}  // namespace
}  // namespace imp::pipeline
