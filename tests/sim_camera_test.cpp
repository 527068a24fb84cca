#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <set>

#include "hal/camera_rate.hpp"
#include "hal/ground_truth.hpp"
#include "runtime/tracking/apriltag_detector.hpp"
#include "sim_devices/register_cameras.hpp"
#include "test_config.hpp"

namespace imp {
namespace {

struct Camera {
  RigContext context;
  std::unique_ptr<StereoCamera> device;
};

Result<Camera> openCamera(const ParamNode& config) {
  DeviceRegistry registry;
  sim::registerSimCameras(registry);
  Camera c;
  auto node = config.atPath({"rig", "devices", "camera"});
  if (!node) return std::unexpected(node.error());
  auto device = registry.create<StereoCamera>({"camera", **node, test::withRunConfig(c.context, config)});
  if (!device) return std::unexpected(device.error());
  c.device = std::move(*device);
  return c;
}

// The default run with its camera replaced by a sim camera with `extra` settings
// (YAML lines, indented for the camera map).
ParamNode configWithCamera(const std::string& extra) {
  return test::withSection(test::loadDefaultConfig(), "rig",
                           "devices:\n  camera:\n    backend: sim\n    calibration: " +
                               test::configPath("calibration/sim-stereo.yaml") + "\n" + extra);
}

// The rendered tags, detected by libapriltag, sit where the ground truth says: the
// renderer's projection and lens model are right, in both eyes.
TEST(SimCamera, DetectedTagCornersMatchGroundTruthInBothEyes) {
  auto cam = openCamera(test::loadDefaultConfig());
  ASSERT_TRUE(cam) << cam.error().message;
  ASSERT_TRUE(cam->device->start());
  // Full-resolution quads: this checks the renderer, so the detector is at its most exact.
  auto detector = tracking::AprilTagDetector::create({.decimate = 1.0f});
  ASSERT_TRUE(detector);
  int compared = 0;
  double worst = 0;
  Eigen::Vector2d bias = Eigen::Vector2d::Zero();
  cv::Mat gray;
  for (int i = 0; i < 150; i += 15) {
    auto lease = cam->device->acquire(1'000'000'000);
    ASSERT_TRUE(lease) << lease.error().message;
    for (int skip = 0; skip < 14; ++skip) (void)cam->device->acquire(1'000'000'000);  // time moves on
    const StereoFrame& f = **lease;
    ASSERT_NE(f.truth, nullptr);
    for (int eye = 0; eye < 2; ++eye) {
      const ImageView& img = eye == 0 ? f.left : f.right;
      const EyeTruth& truth = eye == 0 ? f.truth->left : f.truth->right;
      cv::cvtColor(cv::Mat(img.height, img.width, CV_8UC3, img.data, img.stride), gray, cv::COLOR_BGR2GRAY);
      auto found = (*detector)->detect({gray.cols, gray.rows, gray.step, PixelFormat::Gray8, gray.data});
      ASSERT_TRUE(found);
      for (const TagTruth& t : truth.tags) {
        if (!t.inView || t.occluded || t.sidePx < 20) continue;
        const tracking::TagDetection* hit = nullptr;
        for (const auto& d : **found)
          if (d.id == t.id) hit = &d;
        ASSERT_NE(hit, nullptr) << "tag " << t.id << " not detected in eye " << eye << " frame " << f.sequence;
        for (int c = 0; c < 4; ++c) {
          const double err = (hit->cornersPx[c] - t.cornersPx[c]).norm();
          bias += hit->cornersPx[c] - t.cornersPx[c];
          worst = std::max(worst, err);
          EXPECT_LT(err, 0.5) << "tag " << t.id << " corner " << c << " eye " << eye << " frame " << f.sequence;
        }
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 60);
  bias /= 4.0 * compared;
  std::printf("compared %d tags, worst corner error %.3f px, mean offset (%.3f, %.3f) px\n", compared, worst,
              bias.x(), bias.y());
  EXPECT_LT(bias.norm(), 0.1);  // no systematic offset between renderer and detector conventions
}

TEST(SimCamera, GroundTruthFingertipMaskAndHoveredControl) {
  auto cam = openCamera(test::loadDefaultConfig());
  ASSERT_TRUE(cam) << cam.error().message;
  ASSERT_TRUE(cam->device->start());
  // Frame 30 is t = 1.0 s: the fingertip touches the power button (scenario).
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(cam->device->acquire(1'000'000'000));
  auto lease = cam->device->acquire(1'000'000'000);
  ASSERT_TRUE(lease);
  const FrameTruth& truth = *(*lease)->truth;
  EXPECT_DOUBLE_EQ(truth.simTimeS, 1.0);
  EXPECT_EQ(truth.hoveredControl, "power");
  for (const EyeTruth* eye : {&truth.left, &truth.right}) {
    ASSERT_TRUE(eye->fingertipInView);
    EXPECT_GT(eye->fingertipDepthM, 0.2);
    // The hand mask covers the finger just behind the tip.
    const Eigen::Vector2d tip = eye->fingertipPx;
    int hand = 0;
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) hand += eye->handMask.row(int(tip.y()) + 6 + dy)[int(tip.x()) + 4 + dx] ? 1 : 0;
    EXPECT_GT(hand, 0);
    // Poses are consistent: the left and right board poses differ by the extrinsics.
  }
  const Eigen::Isometry3d T_R_L = cam->device->calibration().T_camR_camL();
  const Eigen::Isometry3d predicted = T_R_L * truth.left.T_cam_board;
  EXPECT_LT((predicted.matrix() - truth.right.T_cam_board.matrix()).norm(), 1e-9);
}

TEST(SimCamera, LifecycleAndBufferPool) {
  auto cam = openCamera(test::loadDefaultConfig());
  ASSERT_TRUE(cam) << cam.error().message;
  auto early = cam->device->acquire(1000);
  ASSERT_FALSE(early);
  EXPECT_EQ(early.error().code, ErrorCode::InvalidState);
  EXPECT_NE(early.error().message.find("configured"), std::string::npos);
  ASSERT_TRUE(cam->device->start());
  EXPECT_FALSE(cam->device->configure(cam->device->mode()));  // not while running
  std::vector<FrameLease> held;
  for (int i = 0; i < cam->device->bufferCount(); ++i) {
    auto lease = cam->device->acquire(1'000'000'000);
    ASSERT_TRUE(lease);
    held.push_back(std::move(*lease));
  }
  auto none = cam->device->acquire(1'000'000'000);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("buffers are lent out"), std::string::npos);
  std::set<const std::uint8_t*> pool;
  for (const FrameLease& l : held) pool.insert(l->left.data);
  EXPECT_EQ(pool.size(), held.size());  // distinct buffers
  held.clear();  // queue every buffer back
  auto again = cam->device->acquire(1'000'000'000);
  ASSERT_TRUE(again);
  EXPECT_EQ((*again)->droppedTotal, 1u);  // the frame that found no buffer was dropped
  EXPECT_TRUE(pool.count((*again)->left.data));  // recycled, not allocated
  ASSERT_TRUE(cam->device->stop());
}

TEST(SimCamera, DroppedFramesLeaveSequenceGaps) {
  auto cam = openCamera(configWithCamera("    supersample: 1\n    faults: {drop_every: 3}\n"));
  ASSERT_TRUE(cam) << cam.error().message;
  ASSERT_TRUE(cam->device->start());
  std::vector<std::uint64_t> sequences;
  std::uint64_t dropped = 0;
  for (int i = 0; i < 6; ++i) {
    auto lease = cam->device->acquire(1'000'000'000);
    ASSERT_TRUE(lease);
    sequences.push_back((*lease)->sequence);
    dropped = (*lease)->droppedTotal;
  }
  EXPECT_EQ(sequences, (std::vector<std::uint64_t>{0, 1, 2, 4, 5, 7}));
  EXPECT_EQ(dropped, 2u);
}

TEST(SimCamera, DisconnectAndReconnect) {
  auto cam = openCamera(
      configWithCamera("    supersample: 1\n    fps: 10\n    faults: {disconnect_at: 0.25, reconnect_at: 0.5}\n"));
  ASSERT_TRUE(cam) << cam.error().message;
  ASSERT_TRUE(cam->device->start());
  std::string pattern;
  std::uint64_t lastSeq = 0;
  for (int i = 0; i < 8; ++i) {
    auto lease = cam->device->acquire(1'000'000'000);
    pattern += lease ? 'F' : (lease.error().code == ErrorCode::Disconnected ? 'D' : '?');
    if (lease) lastSeq = (*lease)->sequence;
  }
  EXPECT_EQ(pattern, "FFFDDFFF");  // frames at 0.3 and 0.4 s fall in the window
  EXPECT_EQ(lastSeq, 7u);
}

TEST(SimCamera, ADroppedEyeGoesOnMonoUntilItIsBack) {
  auto cam = openCamera(configWithCamera(
      "    supersample: 1\n    fps: 10\n    faults: {drop_eye: right, disconnect_at: 0.25, reconnect_at: 0.5}\n"));
  ASSERT_TRUE(cam) << cam.error().message;
  ASSERT_TRUE(cam->device->start());
  std::string pattern;
  std::uint64_t mono = 0;
  for (int i = 0; i < 8; ++i) {
    auto lease = cam->device->acquire(1'000'000'000);
    ASSERT_TRUE(lease) << lease.error().message;  // never Disconnected: the left eye goes on
    const StereoFrame& f = **lease;
    ASSERT_FALSE(f.left.empty());
    pattern += f.right.empty() ? 'L' : 'S';
    if (f.right.empty()) {
      EXPECT_EQ(f.timestampRight, f.timestampLeft);
    }
    ASSERT_NE(f.truth, nullptr);  // the truth stays whole: the gone eye's pose is still known
    mono = f.monoTotal;
  }
  EXPECT_EQ(pattern, "SSSLLSSS");  // the frames at 0.3 and 0.4 s fall in the window
  EXPECT_EQ(mono, 2u);
  auto bad = openCamera(configWithCamera("    faults: {drop_eye: middle, disconnect_at: 1}\n"));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("drop_eye: expected left or right"), std::string::npos) << bad.error().message;
}

TEST(SimCamera, BadCameraConfigNamesTheKey) {
  auto cam = openCamera(configWithCamera("    fps: -5\n"));
  ASSERT_FALSE(cam);
  EXPECT_NE(cam.error().message.find("test:rig:5: devices.camera.fps: must be within [1, 240] fps"), std::string::npos)
      << cam.error().message;
  // Issue 30: 0.2 fps passed, and every frame then came after the frame loop's 1 s wait.
  auto slow = openCamera(configWithCamera("    fps: 0.2\n"));
  ASSERT_FALSE(slow);
  EXPECT_NE(slow.error().message.find("devices.camera.fps: must be within [1, 240] fps"), std::string::npos)
      << slow.error().message;
  EXPECT_EQ(noFrameWithin("camera 'camera'", 1, 0.2),
            "camera 'camera': no frame within the timeout of 1 s at 0.2 fps (a frame every 5 s)");
  ParamNode missingCalib = test::withSection(test::loadDefaultConfig(), "rig", "devices:\n  camera:\n    backend: sim\n    calibration: /nonexistent.yaml\n");
  auto c2 = openCamera(missingCalib);
  ASSERT_FALSE(c2);
  EXPECT_NE(c2.error().message.find("calibration"), std::string::npos) << c2.error().message;
  EXPECT_NE(c2.error().message.find("/nonexistent.yaml"), std::string::npos);
}

}  // namespace
}  // namespace imp
