// The simulated visuo-haptic desk: the sim camera draws the haptic arm where the sim
// haptic device's kinematics puts it at the frame's time (one shared arm) and the gloved
// hand holding its stylus, its silhouette is the truth mask, the view without the device
// (and the glove) equals the frame outside them, and the room behind the desk is
// textured, deterministic and checked key by key.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "hal/ground_truth.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/lens_model.hpp"
#include "sim_devices/register_cameras.hpp"
#include "sim_devices/register_inputs.hpp"
#include "sim_devices/scene.hpp"
#include "sim_devices/sim_haptic.hpp"
#include "runtime/vhmr/device_mask.hpp"
#include "runtime/vision/hsi_segmenter.hpp"
#include "test_config.hpp"

namespace imp {
namespace {

// The run config in fast pace; `fps` below the rig's 30 makes each frame a bigger step
// of sim time (the arm is stepped at 1 kHz all the same), so tests reach later times
// without rendering every frame in between.
ParamNode deskConfig(const std::string& file = "sim/vhmr.yaml", int fps = 30) {
  auto config = config::loadYaml(test::configPath(file));
  EXPECT_TRUE(config) << (config ? "" : config.error().message);
  if (!config) return {};
  ParamNode scenario = *config->find("scenario");
  scenario.set("pace", ParamNode::scalar("fast", "test", 0, "scenario.pace"));
  config->set("scenario", scenario);
  ParamNode rig = *config->find("rig"), devices = *rig.find("devices"), camera = *devices.find("camera");
  camera.set("fps", ParamNode::scalar(std::to_string(fps), "test", 0, "rig.devices.camera.fps"));
  devices.set("camera", camera);
  rig.set("devices", devices);
  config->set("rig", rig);
  return *config;
}

struct DeskRig {
  RigContext context;
  DeviceRegistry registry;
  std::unique_ptr<StereoCamera> camera;
  std::unique_ptr<HapticDevice> haptic;

  explicit DeskRig(const ParamNode& config, bool hapticFirst = false) {
    sim::registerSimCameras(registry);
    sim::registerSimInputs(registry);
    test::withRunConfig(context, config);
    const ParamNode& devices = **config.atPath({"rig", "devices"});
    auto openCamera = [&] {
      auto c = registry.create<StereoCamera>({"camera", *devices.find("camera"), context});
      EXPECT_TRUE(c) << (c ? "" : c.error().message);
      if (c) camera = std::move(*c);
    };
    auto openHaptic = [&] {
      auto h = registry.create<HapticDevice>({"haptic", *devices.find("haptic"), context});
      EXPECT_TRUE(h) << (h ? "" : h.error().message);
      if (h) haptic = std::move(*h);
    };
    if (hapticFirst) openHaptic(), openCamera();
    else openCamera(), openHaptic();
    if (camera) {
      EXPECT_TRUE(camera->start());
    }
    if (haptic) {
      EXPECT_TRUE(haptic->start());
    }
  }
  // The frame at index n (frames before it are skipped).
  FrameLease frame(int n) {
    FrameLease lease;
    for (int i = 0; i <= n; ++i) {
      auto l = camera->acquire(1'000'000'000);
      EXPECT_TRUE(l) << (l ? "" : l.error().message);
      if (l) lease = std::move(*l);
    }
    return lease;
  }
};

// The arm as the test projects it from the kinematics alone: each link's capsule (HAL
// chain, joint angles, base pose), the base block's hull, through the calibrated lens.
cv::Mat expectedSilhouette(const FrameTruth& truth, const EyeTruth& eye, const CameraIntrinsics& in) {
  cv::Mat mask(in.height, in.width, CV_8U, cv::Scalar(0));
  const KinematicChain chain = sim::SimHapticGeometry::chain();
  const std::vector<Eigen::Isometry3d> links = linkPoses(chain, truth.deviceJoints);
  const Eigen::Isometry3d T_cam_base = eye.T_cam_board * truth.T_board_deviceBase;
  const sim::SceneArm arm;  // the block's size
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Eigen::Vector3d a = T_cam_base * links[i] * Eigen::Vector3d(0, 0, i == 0 ? arm.blockSize.z() : 0.0);
    const Eigen::Vector3d b = T_cam_base * links[i] * chain.links[i].end;
    for (int s = 0; s <= 20; ++s) {  // a capsule as discs along its axis
      const Eigen::Vector3d p = a + (b - a) * (s / 20.0);
      const Eigen::Vector2d px = calibration::projectDistorted(in, p);
      cv::circle(mask, cv::Point(int(std::lround(px.x())), int(std::lround(px.y()))),
                 int(std::lround(in.K(0, 0) * chain.links[i].radius / p.z())), cv::Scalar(255), cv::FILLED);
    }
  }
  std::vector<cv::Point> hull, corners;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c((k & 1 ? 0.5 : -0.5) * arm.blockSize.x(), (k & 2 ? 0.5 : -0.5) * arm.blockSize.y(),
                            k & 4 ? arm.blockSize.z() : 0.0);
    const Eigen::Vector2d px = calibration::projectDistorted(in, T_cam_base * c);
    corners.emplace_back(int(std::lround(px.x())), int(std::lround(px.y())));
  }
  cv::convexHull(corners, hull);
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  return mask;
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  const double both = cv::countNonZero(a & b), either = cv::countNonZero(a | b);
  return either > 0 ? both / either : 0;
}

TEST(SimHapticDesk, TheArmIsDrawnWhereItsKinematicsPutsIt) {
  DeskRig rig(deskConfig("sim/vhmr.yaml", 2));
  ASSERT_TRUE(rig.camera && rig.haptic);
  std::array<double, kMaxHapticJoints> previous{};
  for (int step : {0, 1, 1, 3}) {  // t = 0, 1, 2, 4 s
    FrameLease f = rig.frame(step);
    ASSERT_TRUE(f);
    const FrameTruth& truth = *f->truth;
    ASSERT_TRUE(truth.devicePresent);
    // The device reads the same arm at the same sim time.
    auto state = rig.haptic->readState();
    ASSERT_TRUE(state) << state.error().message;
    for (int j = 0; j < 3; ++j) EXPECT_EQ(state->jointAngles[j], truth.deviceJoints[j]) << "t " << truth.simTimeS;
    EXPECT_NE(truth.deviceJoints, previous) << "the hand moves the arm";
    previous = truth.deviceJoints;
    for (int e = 0; e < 2; ++e) {
      const EyeTruth& eye = e == 0 ? truth.left : truth.right;
      const CameraIntrinsics& in = e == 0 ? rig.camera->calibration().left : rig.camera->calibration().right;
      ASSERT_NE(eye.deviceMask.data, nullptr);
      // The hand holding the stylus (`haptic.grip`) is in front of it: not device.
      const cv::Mat hand = toMat(eye.handMask) > 0;
      const cv::Mat drawn = toMat(eye.deviceMask) > 0, expected = expectedSilhouette(truth, eye, in) & ~hand;
      EXPECT_GT(cv::countNonZero(drawn), 3000);
      EXPECT_GT(iou(drawn, expected), 0.9) << "eye " << e << " t " << truth.simTimeS;
      // The stylus tip the device reports lies on the drawn stylus or in the hand round it.
      const Eigen::Vector3d tip = eye.T_cam_board * truth.T_board_deviceBase * state->T_base_tip.translation();
      const Eigen::Vector2d px = calibration::projectDistorted(in, tip);
      cv::Mat near;
      cv::dilate(drawn | hand, near, cv::Mat::ones(5, 5, CV_8U));
      EXPECT_GT(near.at<std::uint8_t>(int(std::lround(px.y())), int(std::lround(px.x()))), 0) << "tip at " << px.transpose();
    }
  }
}

TEST(SimHapticDesk, TheCameraDrawsTheForceTheDeviceIsCommanded) {
  DeskRig rig(deskConfig("sim/vhmr.yaml", 1), /*hapticFirst=*/true);
  ASSERT_TRUE(rig.camera && rig.haptic);
  ASSERT_TRUE(rig.haptic->commandForce(Eigen::Vector3d(0, 0, 2.0)));  // lifts the tip 1 cm against the hand
  FrameLease f = rig.frame(1);
  ASSERT_TRUE(f);
  auto state = rig.haptic->readState();
  ASSERT_TRUE(state);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(state->jointAngles[j], f->truth->deviceJoints[j]);
  const Eigen::Vector3d tip = sim::SimHapticGeometry::forwardKinematics(f->truth->deviceJoints).translation();
  const Eigen::Vector3d target(0.03, -0.16, 0.06);  // the scenario's hand target at t = 1 s
  EXPECT_NEAR(tip.z() - target.z(), 2.0 / 200, 2e-3);
}

TEST(SimHapticDesk, TheViewWithoutTheDeviceEqualsTheFrameOutsideItAndTheHandOnIt) {
  DeskRig rig(deskConfig("sim/vhmr.yaml", 2));
  ASSERT_TRUE(rig.camera);
  FrameLease f = rig.frame(1);
  ASSERT_TRUE(f);
  for (int e = 0; e < 2; ++e) {
    const EyeTruth& eye = e == 0 ? f->truth->left : f->truth->right;
    ASSERT_NE(eye.background.data, nullptr);
    const cv::Mat frame = toMat(e == 0 ? f->left : f->right), background = toMat(eye.background);
    const cv::Mat mask = toMat(eye.deviceMask), hand = toMat(eye.handMask);
    ASSERT_GT(cv::countNonZero(hand), 1000) << "the hand holding the stylus is drawn";
    cv::Mat grown, diff, grey;
    cv::dilate(mask | hand, grown, cv::getStructuringElement(cv::MORPH_ELLIPSE, {9, 9}));  // 4 px: edges and blur
    cv::absdiff(frame, background, diff);
    cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
    grey.setTo(0, grown);
    EXPECT_EQ(cv::countNonZero(grey), 0) << "eye " << e << ": pixels differ outside the device and the hand";
    cv::Mat inside;
    cv::absdiff(frame, background, inside);
    for (const cv::Mat& m : {mask, hand})
      EXPECT_GT(cv::mean(inside, m)[0] + cv::mean(inside, m)[1] + cv::mean(inside, m)[2], 30.0)
          << "the device and the glove are drawn over the background";
  }
}

TEST(SimHapticDesk, TheArmCoversNoBoardTagAndTheRoomIsTextured) {
  DeskRig rig(deskConfig("sim/vhmr.yaml", 2));
  ASSERT_TRUE(rig.camera);
  for (int step : {0, 3, 3, 3}) {  // t = 0, 2, 4, 6 s
    FrameLease f = rig.frame(step);
    ASSERT_TRUE(f);
    for (const TagTruth& t : f->truth->left.tags) {
      EXPECT_TRUE(t.inView) << "tag " << t.id << " t " << f->truth->simTimeS;
      EXPECT_FALSE(t.occluded) << "tag " << t.id << " t " << f->truth->simTimeS;
    }
  }
  // Not a flat colour: the wood, the wall and its pictures, the shelf vary.
  FrameLease f = rig.frame(0);
  ASSERT_TRUE(f);
  cv::Mat grey;
  cv::cvtColor(toMat(f->left), grey, cv::COLOR_BGR2GRAY);
  cv::Mat blurred;
  cv::GaussianBlur(grey, blurred, {0, 0}, 3);  // above the sensor noise
  cv::Scalar mean, stddev;
  cv::meanStdDev(blurred, mean, stddev);
  EXPECT_GT(stddev[0], 20.0);
}

TEST(SimHapticDesk, TheRoomIsTheSameForTheSameSeed) {
  DeskRig a(deskConfig()), b(deskConfig());
  ParamNode other = deskConfig();
  ParamNode scenario = *other.find("scenario");
  scenario.set("seed", ParamNode::scalar("12", "test", 0, "scenario.seed"));
  other.set("scenario", scenario);
  DeskRig c(other);
  FrameLease fa = a.frame(3), fb = b.frame(3), fc = c.frame(3);
  ASSERT_TRUE(fa && fb && fc);
  EXPECT_EQ(cv::norm(toMat(fa->left), toMat(fb->left), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(toMat(fa->left), toMat(fc->left), cv::NORM_L1) / (800.0 * 600 * 3), 2.0);
}

TEST(SimHapticDesk, WithoutABaseNoArmIsDrawn) {
  DeskRig rig(deskConfig("sim/vhmr-capture.yaml"));
  ASSERT_TRUE(rig.camera);
  FrameLease f = rig.frame(0);
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->truth->devicePresent);
  EXPECT_EQ(f->truth->left.deviceMask.data, nullptr);
  EXPECT_EQ(f->truth->left.background.data, nullptr);  // its rig does not ask for it
  DeskRig defaultRig(test::loadDefaultConfig());  // the default run: unchanged
  FrameLease d = defaultRig.frame(0);
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->truth->devicePresent);
}

// The gloved hand holding the stylus (`haptic.grip`): it covers the handle, the key-colour
// segmentation finds it as the truth has it, and the view without the device has no glove.
TEST(SimHapticDesk, TheHandHoldingTheStylusIsTheGloveTheSegmentationFinds) {
  DeskRig rig(deskConfig("sim/vhmr.yaml", 2));
  ASSERT_TRUE(rig.camera && rig.haptic);
  const vision::HsiSegmenter segmenter{vision::KeyColorParams{}};
  for (int step : {0, 2}) {
    FrameLease f = rig.frame(step);
    ASSERT_TRUE(f);
    auto state = rig.haptic->readState();
    ASSERT_TRUE(state) << state.error().message;
    for (int e = 0; e < 2; ++e) {
      const EyeTruth& eye = e == 0 ? f->truth->left : f->truth->right;
      const CameraIntrinsics& in = e == 0 ? rig.camera->calibration().left : rig.camera->calibration().right;
      const cv::Mat truth = toMat(eye.handMask) > 0;
      ASSERT_GT(cv::countNonZero(truth), 3000) << "eye " << e;
      // 3 cm up the stylus from its tip: inside the grip.
      const Eigen::Vector3d up = -sim::SimHapticGeometry::chain().links.back().end.normalized();
      const Eigen::Vector3d handle = eye.T_cam_board * f->truth->T_board_deviceBase * (state->T_base_tip * (0.03 * up));
      const Eigen::Vector2d px = calibration::projectDistorted(in, handle);
      EXPECT_GT(truth.at<std::uint8_t>(int(std::lround(px.y())), int(std::lround(px.x()))), 0)
          << "eye " << e << ": the handle at " << px.transpose() << " is not in the hand";
      cv::Mat seen(in.height, in.width, CV_8U), bare(in.height, in.width, CV_8U);
      ASSERT_TRUE(segmenter.segment(e == 0 ? f->left : f->right, toView(seen, PixelFormat::Gray8)));
      EXPECT_GT(iou(seen > 0, truth), 0.85) << "eye " << e;
      ASSERT_TRUE(segmenter.segment(eye.background, toView(bare, PixelFormat::Gray8)));
      EXPECT_LT(cv::countNonZero(bare), cv::countNonZero(truth) / 100) << "a glove in the view without the device";
    }
  }
}

std::string sceneError(const std::string& scenarioYaml) {
  auto scenario = config::parseYaml(scenarioYaml, "scenario_test.yaml");
  EXPECT_TRUE(scenario) << (scenario ? "" : scenario.error().message);
  auto scene = sim::Scene::build(product::ProductModel{}, *scenario);
  EXPECT_FALSE(scene) << scenarioYaml;
  return scene ? std::string() : scene.error().message;
}

TEST(SimHapticDesk, BackgroundAndBaseKeysAreChecked) {
  const std::string head = "head: {keyframes: [{t: 0, position: [0, -0.4, 0.5], look_at: [0, 0, 0]}]}\n";
  for (auto [yaml, expected] : {
           std::pair{"background: {desk: {sise: [1, 1]}}", "unknown key 'sise'"},
           {"background: {desk: {size: [1, 0]}}", "background.desk.size"},
           {"background: {desk: {grain: 9}}", "background.desk.grain"},
           {"background: {wall: {width: 1}}", "background.wall: missing required key 'y'"},
           {"background: {wall: {y: 0.5, pictures: 30}}", "background.wall.pictures"},
           {"background: {boxes: [{position: [0, 0, 0], size: [0.1, 0.1, -1]}]}", "background.boxes[0].size"},
           {"background: {boxes: [{position: [0, 0, 0], size: [0.1, 0.1, 0.1], color_rgb: [0, 0, 300]}]}",
            "background.boxes[0].color_rgb"},
           {"background: {shelf: {position: [0, 0, 0], width: 0.05}}", "at least 0.1 m"},
           {"background: {shelf: {position: [0, 0, 0], books: -1}}", "background.shelf.books"},
           {"background: {lamp: {}}", "unknown key 'lamp'"},
           {"haptic: {base: {position: [0, 0]}}", "haptic.base.position"},
           {"haptic: {base: {position: [0, 0, 0], yaw: 3}}", "unknown key 'yaw'"},
           {"haptic: {base: {position: [0, 0, 0]}, grip: {palm_radius: -0.01}}", "haptic.grip.palm_radius"},
           {"haptic: {base: {position: [0, 0, 0]}, grip: {from_m: 0.04, to_m: 0.045}}", "from_m + 0.01 <= to_m"},
           {"haptic: {base: {position: [0, 0, 0]}, grip: {colour: [1, 2, 3]}}", "unknown key 'colour'"}}) {
    const std::string message = sceneError(head + yaml);
    EXPECT_NE(message.find(expected), std::string::npos) << yaml << " -> " << message;
  }
}

}  // namespace
}  // namespace imp

namespace imp {
namespace {

// Mask D (runtime/vhmr) from what the runtime knows - the device's own kinematic chain and
// joint angles, the config's haptic calibration and inflation - against the simulator's
// true silhouette; the camera pose is the truth's here, so that only the mask is judged.
TEST(SimHapticDesk, TheDeviceMaskCoversTheTrueSilhouetteWithASmallMargin) {
  const ParamNode config = deskConfig("sim/vhmr.yaml", 2);
  DeskRig rig(config);
  ASSERT_TRUE(rig.camera && rig.haptic);
  auto model = vhmr::parseDeviceModel(**config.atPath({"vhmr", "device"}), rig.haptic->kinematics());
  ASSERT_TRUE(model) << model.error().message;
  vhmr::DeviceMasker masker(*model);
  for (int step : {0, 1, 2}) {
    FrameLease f = rig.frame(step);
    ASSERT_TRUE(f);
    auto state = rig.haptic->readState();
    ASSERT_TRUE(state) << state.error().message;
    for (int e = 0; e < 2; ++e) {
      const EyeTruth& eye = e == 0 ? f->truth->left : f->truth->right;
      const CameraIntrinsics& in = e == 0 ? rig.camera->calibration().left : rig.camera->calibration().right;
      cv::Mat D;
      masker.render(in, eye.T_cam_board, vhmr::sampleFromState(*state), D);
      const cv::Mat truth = toMat(eye.deviceMask) > 0;
      const double missed = cv::countNonZero(truth & ~D), total = cv::countNonZero(truth);
      ASSERT_GT(total, 3000);
      EXPECT_LE(missed / total, 0.005) << "eye " << e << " t " << f->truth->simTimeS;
      EXPECT_LT(cv::countNonZero(D), 1.8 * total) << "the margin is a margin, not a blanket";
    }
  }
}

}  // namespace
}  // namespace imp
