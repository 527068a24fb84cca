// The compositor's visuo-haptic passes on Mesa's llvmpipe (headless EGL), on the simulated
// haptic desk (dissertation 6.6.4): with mask D from the device's kinematic chain, joint
// angles and the config's haptic calibration, and the IBR of five captures of the room
// without the device, the device region of the composite is far closer to the
// simulator's true view without the device than plain video is; and where the IBR does
// not reach, the composite is the live image, pixel for pixel. The simulator's no-device
// view and silhouette only score; the masks are built from what the runtime knows, at
// the pose the frame was filmed from (the tracker is judged elsewhere: imp bench vhmr).
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/core/calibration_io.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/ibr/ibr_figures.hpp"
#include "runtime/ibr/ibr_renderer.hpp"
#include "runtime/render/compositor.hpp"
#include "runtime/vhmr/device_mask.hpp"
#include "sim_devices/eye_renderer.hpp"
#include "sim_devices/sim_haptic.hpp"
#include "headless_gl_test.hpp"
#include "test_config.hpp"

namespace imp::render {
namespace {

Eigen::Isometry3d cameraAt(const Eigen::Vector3d& eye) { return sim::lookAt(eye, {0.0, 0.16, 0.10}); }  // T_board_cam

class VhmrCompositorTest : public test::HeadlessGlTest {
 protected:
  void SetUp() override {
    HeadlessGlTest::SetUp();
    if (HasFatalFailure()) return;
    auto config = config::loadYaml(test::configPath("sim/vhmr.yaml"));
    ASSERT_TRUE(config) << config.error().message;
    config_ = *config;
    auto product = product::ProductModel::parse(config_);
    ASSERT_TRUE(product) << product.error().message;
    auto scene = sim::Scene::build(*product, *config_.find("scenario"));
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_TRUE(scene->arm.present);
    scene_ = std::make_unique<sim::Scene>(std::move(*scene));
    eye_ = std::make_unique<sim::EyeRenderer>(*scene_, calibration_.left, sim::RenderSettings{2, 0.6, 2.0, 1.0});
  }

  // The left eye from T_board_cam; with the arm posed by `joints`, or without it.
  cv::Mat film(const Eigen::Isometry3d& T_board_cam, const sim::ArmPose* arm, EyeTruth& truth) {
    cv::Mat bgr(600, 800, CV_8UC3), hand(600, 800, CV_8U);
    device_.create(600, 800, CV_8U);
    background_.create(600, 800, CV_8UC3);
    eye_->render(0.0, T_board_cam, arm, {bgr, hand, arm ? &device_ : nullptr, arm ? &background_ : nullptr}, truth,
                 rng_);
    return bgr;
  }

  // Plain video (no VhmrEye) or the visuo-haptic passes, left eye, read back as BGR.
  cv::Mat composite(Compositor& compositor, cv::Mat& live, const VhmrEye* vhmr) {
    SceneState scene;
    scene.eyes[0].camera = toView(live, PixelFormat::Bgr8);
    scene.eyes[0].vhmr = vhmr;
    auto frame = compositor.process(scene, 0, 1);
    EXPECT_TRUE(frame) << frame.error().message;
    if (!frame) return {};
    cv::Mat bgr;
    cv::cvtColor(toMat(frame->left), bgr, cv::COLOR_RGBA2BGR);
    return bgr;
  }

  ParamNode config_;
  std::unique_ptr<sim::Scene> scene_;
  std::unique_ptr<sim::EyeRenderer> eye_;
  cv::Mat device_, background_;  // the truth of the last film() with the arm: scoring only
  cv::RNG rng_{7};
};

TEST_F(VhmrCompositorTest, TheDeviceRegionIsCloserToTheTrueBackgroundThanPlainVideo) {
  auto compositor = Compositor::create(*surface_, false, calibration_, product::Prototype{}, {});
  ASSERT_TRUE(compositor) << compositor.error().message;
  auto proxy = ibr::ProxyMesh::load(test::configPath("scenes/haptic-desk-proxy.yaml"));
  ASSERT_TRUE(proxy) << proxy.error().message;
  auto ibr = ibr::IbrRenderer::create(calibration_, std::move(*proxy), 5);
  ASSERT_TRUE(ibr) << ibr.error().message;
  std::vector<cv::Mat> captures;  // the room before the device was put on the desk
  for (int i = 0; i < 5; ++i) {
    EyeTruth unused;
    const Eigen::Isometry3d T_board_cam = cameraAt({-0.12 + 0.06 * i, -0.42, 0.46});
    captures.push_back(film(T_board_cam, nullptr, unused));
    ASSERT_TRUE((*ibr)->addSource(toView(captures.back(), PixelFormat::Bgr8), 0, T_board_cam.inverse()));
  }
  ASSERT_TRUE((*compositor)->enableVhmr(**ibr, vhmr::ToolModel{}));

  // The device on the desk, its stylus at the workspace centre, seen from between captures.
  const auto joints = sim::SimHapticGeometry::inverseKinematics(sim::SimHapticGeometry::nominalCentre());
  const sim::ArmPose arm = scene_->armPose(joints);
  const Eigen::Isometry3d T_board_cam = cameraAt({-0.03, -0.43, 0.47});
  EyeTruth truth;
  cv::Mat live = film(T_board_cam, &arm, truth);
  const cv::Mat trueDevice = device_ > 0, trueBackground = background_.clone();
  ASSERT_GT(cv::countNonZero(trueDevice), 5000);

  auto model = vhmr::parseDeviceModel(**config_.atPath({"vhmr", "device"}), sim::SimHapticGeometry::chain());
  ASSERT_TRUE(model) << model.error().message;
  vhmr::DeviceMasker masker(*model);
  vhmr::HapticSample sample;
  sample.valid = true;
  sample.jointCount = 3;
  sample.jointAngles = joints;
  cv::Mat D;
  masker.render(calibration_.left, T_board_cam.inverse(), sample, D);
  VhmrEye eye;
  eye.T_cam_board = T_board_cam.inverse();
  eye.repaint = toView(D, PixelFormat::Gray8);  // no hand, no tool: B = D

  const cv::Mat plain = composite(**compositor, live, nullptr);
  const cv::Mat erased = composite(**compositor, live, &eye);
  ASSERT_FALSE(plain.empty() || erased.empty());
  const double plainDb = ibr::psnr(trueBackground, plain, trueDevice);
  const double erasedDb = ibr::psnr(trueBackground, erased, trueDevice);
  std::printf("device region against the true background: plain video %.1f dB, VHMR %.1f dB (%d device pixels)\n",
              plainDb, erasedDb, cv::countNonZero(trueDevice));
  EXPECT_GT(erasedDb, plainDb + 10.0);
  EXPECT_GT(erasedDb, 32.0);  // 40 dB measured on llvmpipe: the margin is for other Mesa versions

  // Where the IBR of B draws nothing (its coverage, alpha, is 0) the picture is the live image.
  ibr::IbrView region;
  region.T_cam_board = eye.T_cam_board;
  region.removalMask = eye.repaint;
  auto coverage = (*ibr)->render(region);
  ASSERT_TRUE(coverage) << coverage.error().message;
  cv::Mat alpha, diff;
  cv::extractChannel(*coverage, alpha, 3);
  cv::absdiff(erased, plain, diff);
  EXPECT_EQ(cv::norm(diff, cv::NORM_INF, alpha == 0), 0.0);
  EXPECT_GT(cv::countNonZero(alpha == 0), 800 * 600 / 2) << "the IBR stays near the device";
  cv::Mat sheet;
  cv::hconcat(std::vector<cv::Mat>{live, erased, trueBackground}, sheet);
  cv::imwrite(::testing::TempDir() + "vhmr_composited.png", sheet);
}

}  // namespace
}  // namespace imp::render
