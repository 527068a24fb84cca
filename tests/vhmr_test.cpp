// The visuo-haptic masks on hand-made inputs (dissertation 6.5, 6.6.4): the mask algebra
// R = D ∪ H, O = VG ∪ CH, B = R − O; the hand in front of the tool only over its handle;
// S projected to pixels against a hand-computed pinhole projection; the hand mask shift;
// the device and tool configs' errors naming the key.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "runtime/core/yaml_loader.hpp"
#include "runtime/vhmr/capsule_raster.hpp"
#include "runtime/vhmr/device_mask.hpp"
#include "runtime/vhmr/eye_masks.hpp"
#include "runtime/vhmr/hand_shift.hpp"
#include "runtime/vhmr/mask_algebra.hpp"
#include "runtime/vhmr/tool_model.hpp"
#include "runtime/vhmr/vhmr_settings.hpp"

namespace imp::vhmr {
namespace {

cv::Mat mask(std::initializer_list<int> rows, int cols) {
  cv::Mat m(static_cast<int>(rows.size()) / cols, cols, CV_8U);
  int i = 0;
  for (int v : rows) m.at<std::uint8_t>(i / cols, i % cols) = v ? 255 : 0, ++i;
  return m;
}

bool same(const cv::Mat& a, const cv::Mat& b) { return a.size() == b.size() && cv::countNonZero(a != b) == 0; }

TEST(MaskAlgebra, RemovalIsTheUnionAndRepaintIsRemovalLessOverlay) {
  const cv::Mat D = mask({1, 1, 0, 0,  1, 1, 0, 0,  0, 0, 0, 0}, 4);
  const cv::Mat H = mask({0, 0, 0, 0,  0, 1, 1, 0,  0, 0, 0, 0}, 4);
  const cv::Mat VG = mask({1, 0, 0, 0,  0, 0, 0, 0,  0, 0, 0, 1}, 4);
  const cv::Mat CH = mask({0, 0, 0, 0,  0, 0, 1, 1,  0, 0, 0, 0}, 4);
  cv::Mat R, O, B;
  removalMask(D, H, R);
  overlayMask(VG, CH, O);
  repaintMask(R, O, B);
  EXPECT_TRUE(same(R, mask({1, 1, 0, 0,  1, 1, 1, 0,  0, 0, 0, 0}, 4)));
  EXPECT_TRUE(same(O, mask({1, 0, 0, 0,  0, 0, 1, 1,  0, 0, 0, 1}, 4)));
  // The device corner under the tool and the hand pixel under the moved hand are not rebuilt.
  EXPECT_TRUE(same(B, mask({0, 1, 0, 0,  1, 1, 0, 0,  0, 0, 0, 0}, 4)));
}

TEST(MaskAlgebra, EmptyMasksMeanNone) {
  const cv::Mat D = mask({1, 0,  0, 1}, 2);
  cv::Mat R, B;
  removalMask(D, {}, R);
  EXPECT_TRUE(same(R, D));
  repaintMask(R, {}, B);
  EXPECT_TRUE(same(B, D));
  removalMask({}, {}, R);
  EXPECT_TRUE(R.empty());
}

TEST(MaskAlgebra, TheHandIsInFrontOfTheToolOnlyOverItsHandle) {
  const cv::Mat CH = mask({1, 1, 1, 1}, 4);
  const cv::Mat shaft = mask({0, 0, 1, 1}, 4);  // the tool's part other than the handle
  cv::Mat front;
  handInFront(CH, shaft, front);
  EXPECT_TRUE(same(front, mask({1, 1, 0, 0}, 4)));
}

CameraIntrinsics pinhole() {
  CameraIntrinsics in;
  in.width = 640, in.height = 480;
  in.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  in.distortion.setZero();
  return in;
}

TEST(HandShift, SeparationProjectsAsItsOriginAndTipDo) {
  // Origin at (0.1, 0, 0.5): u = 320 + 500*0.1/0.5 = 420, v = 240. Tip at (0.1, 0.02, 0.4):
  // u = 320 + 500*0.1/0.4 = 445, v = 240 + 500*0.02/0.4 = 265.
  const Eigen::Vector2d px = projectSeparation(pinhole(), {0.1, 0, 0.5}, {0, 0.02, -0.1});
  EXPECT_NEAR(px.x(), 25.0, 1e-9);
  EXPECT_NEAR(px.y(), 25.0, 1e-9);
  EXPECT_EQ(projectSeparation(pinhole(), {0, 0, 0.5}, {0, 0, -0.49}), Eigen::Vector2d::Zero());  // tip behind near
}

TEST(HandShift, TheMaskMovesByWholePixelsAndLeavesZerosBehind) {
  const cv::Mat H = mask({1, 0, 0,  0, 0, 0,  0, 0, 0}, 3);
  cv::Mat CH;
  shiftMask(H, {1.4, 2.2}, CH);
  EXPECT_TRUE(same(CH, mask({0, 0, 0,  0, 0, 0,  0, 1, 0}, 3)));
  shiftMask(H, {-1, 0}, CH);
  EXPECT_EQ(cv::countNonZero(CH), 0);
}

TEST(CapsuleRaster, ACapsuleFacingTheCameraIsADiscOfItsProjectedRadius) {
  cv::Mat m(480, 640, CV_8U, cv::Scalar(0));
  CapsuleRaster(pinhole()).capsule(m, {0, 0, 0.5}, {0, 0, 0.5}, 0.01, 255);  // r = 500 * 0.01 / 0.5 = 10 px
  // The polygon round the disc, filled with the pixels its outline passes through, reaches
  // out to about r + 1/2: the mask errs on the covering side, the side a removal mask wants.
  EXPECT_NEAR(cv::countNonZero(m), 3.14159 * 10.5 * 10.5, 20);
  EXPECT_EQ(m.at<std::uint8_t>(240, 320), 255);
  EXPECT_EQ(m.at<std::uint8_t>(240, 330), 255);  // on the radius
  EXPECT_EQ(m.at<std::uint8_t>(240, 332), 0);
}

ParamNode yaml(const std::string& text) {
  auto n = config::parseYaml(text, "vhmr_test.yaml");
  EXPECT_TRUE(n) << (n ? "" : n.error().message);
  return n ? *n : ParamNode{};
}

TEST(VhmrConfig, BadDeviceAndToolSectionsNameTheKey) {
  KinematicChain chain;
  chain.links.push_back({"l", {}, Eigen::Vector3d::UnitZ(), {0, 0, 0.1}, 0.01});
  auto noBase = parseDeviceModel(yaml("inflate_m: 0.004\n"), chain);
  ASSERT_FALSE(noBase);
  EXPECT_NE(noBase.error().message.find("base"), std::string::npos) << noBase.error().message;
  auto badInflate = parseDeviceModel(yaml("base: {position: [0, 0, 0]}\ninflate_px: 99\n"), chain);
  ASSERT_FALSE(badInflate);
  EXPECT_NE(badInflate.error().message.find("inflate_px"), std::string::npos) << badInflate.error().message;
  auto noChain = parseDeviceModel(yaml("base: {position: [0, 0, 0]}\n"), KinematicChain{});
  EXPECT_FALSE(noChain);
  auto good = parseDeviceModel(yaml("base: {position: [0.1, 0, 0]}\ninflate_m: 0.002\n"), chain);
  ASSERT_TRUE(good) << good.error().message;
  EXPECT_DOUBLE_EQ(good->T_board_base.translation().x(), 0.1);
  EXPECT_DOUBLE_EQ(good->inflateM, 0.002);
  auto tool = parseToolModel(yaml("handle: {from: [0, 0, 0], to: [0, 0, 1], radius: 0.5}\n"
                                  "shaft: {from: [0, 0, 0], to: [0, 0, 1], radius: 0.01}\n"));
  ASSERT_FALSE(tool);
  EXPECT_NE(tool.error().message.find("radius"), std::string::npos) << tool.error().message;
}

TEST(VhmrConfig, TheSectionTakesDeviceToolAndDatasetOnly) {
  KinematicChain chain;
  chain.links.push_back({"l", {}, Eigen::Vector3d::UnitZ(), {0, 0, 0.1}, 0.01});
  auto typo = parseVhmrSettings(yaml("device: {base: {position: [0, 0, 0]}}\ndatset: out/scene\n"), chain);
  ASSERT_FALSE(typo);
  EXPECT_NE(typo.error().message.find("datset"), std::string::npos) << typo.error().message;
  auto noDevice = parseVhmrSettings(yaml("dataset: out/scene\n"), chain);
  ASSERT_FALSE(noDevice);
  EXPECT_NE(noDevice.error().message.find("device"), std::string::npos) << noDevice.error().message;
  auto good = parseVhmrSettings(yaml("device: {base: {position: [0, 0, 0]}}\ndataset: out/scene\n"), chain);
  ASSERT_TRUE(good) << good.error().message;
  EXPECT_EQ(good->dataset, "out/scene");
  EXPECT_FALSE(good->tool.present) << "no tool: none drawn";
  EXPECT_EQ(good->device.chain.links.size(), 1u);
  EXPECT_EQ(good->handMarginPx, 2);
  auto wide = parseVhmrSettings(yaml("device: {base: {position: [0, 0, 0]}}\nhand_margin_px: 40\n"), chain);
  ASSERT_FALSE(wide);
  EXPECT_NE(wide.error().message.find("hand_margin_px"), std::string::npos) << wide.error().message;
}

// R takes the hand with a margin (the glove's edge the segmentation misses), while the
// hand drawn over the picture is the one seen: the margin is repainted, not drawn.
TEST(EyeMasks, TheHandIsRemovedWithAMarginAndDrawnAsSeen) {
  DeviceModel model;
  model.chain.links.push_back({"column", {}, Eigen::Vector3d::UnitZ(), {0, 0, 0.01}, 0.001});
  model.T_board_base.translation() = Eigen::Vector3d(1, 1, 0);  // far out of view: no D here
  HapticSample sample;
  sample.valid = true;
  cv::Mat hand(480, 640, CV_8U, cv::Scalar(0));
  hand(cv::Rect(300, 200, 10, 10)).setTo(255);
  Eigen::Isometry3d T_cam_board = Eigen::Isometry3d::Identity();
  T_cam_board.translation() = Eigen::Vector3d(0, 0, 0.5);
  for (int margin : {0, 2}) {
    EyeMasker masker(model, ToolModel{}, margin);
    EyeMasks m;
    masker.build(pinhole(), T_cam_board, hand, sample, m);
    EXPECT_TRUE(same(m.correctedHand, hand)) << "S = 0: the hand is drawn where it was seen";
    const int side = 10 + 2 * margin;
    EXPECT_EQ(cv::countNonZero(m.removal), side * side) << "margin " << margin;
    EXPECT_EQ(cv::countNonZero(m.removal(cv::Rect(300 - margin, 200 - margin, side, side))), side * side);
    EXPECT_EQ(cv::countNonZero(m.repaint), side * side - 100) << "the ring round the hand is repainted";
  }
}

// The masks are kept between frames and computed inside a work rectangle only: frame
// after frame - things moving, the hand leaving, the sample going invalid - they must be
// what a build into new masks gives.
TEST(EyeMasks, MasksKeptFromFrameToFrameEqualMasksBuiltAfresh) {
  DeviceModel model;
  model.chain.links.push_back({"column", {}, Eigen::Vector3d::UnitZ(), {0, 0, 0.08}, 0.01});
  model.chain.links.push_back({"arm", {}, Eigen::Vector3d::UnitX(), {0, 0.1, 0}, 0.008});
  ToolModel tool;
  tool.present = true;
  tool.handle = {{0, 0, 0}, {0, 0, 0.06}, 0.006};
  tool.shaft = {{0, 0, -0.05}, {0, 0, 0}, 0.003};
  EyeMasker masker(model, tool, 2);
  Eigen::Isometry3d T_cam_board = Eigen::Isometry3d::Identity();
  T_cam_board.linear() = Eigen::AngleAxisd(-2.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T_cam_board.translation() = Eigen::Vector3d(-0.05, 0.05, 0.5);
  struct Frame {
    cv::Rect hand;  // empty: no hand mask at all
    Eigen::Vector3d tool, separation;
    bool valid;
  };
  const std::vector<Frame> frames = {{{300, 200, 40, 30}, {0, 0.1, 0.05}, {0, 0, 0}, true},
                                     {{100, 50, 60, 90}, {0.05, 0.05, 0.1}, {0.01, -0.02, 0}, true},
                                     {{0, 0, 0, 0}, {0.02, 0.1, 0.02}, {0, 0, 0.01}, true},
                                     {{500, 400, 80, 60}, {0, 0.1, 0.05}, {0.03, 0.03, 0}, true},
                                     {{500, 400, 80, 60}, {0, 0.1, 0.05}, {0, 0, 0}, false},
                                     {{620, 10, 30, 30}, {-0.05, 0.12, 0.03}, {-0.02, 0, 0}, true}};
  EyeMasks kept;
  int shifted = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    cv::Mat hand;
    if (!f.hand.empty()) {
      hand = cv::Mat(480, 640, CV_8U, cv::Scalar(0));
      hand(f.hand & cv::Rect(0, 0, 640, 480)).setTo(255);
    }
    HapticSample sample;
    sample.valid = f.valid;
    sample.jointCount = 2;
    sample.jointAngles[0] = 0.3 * static_cast<double>(i), sample.jointAngles[1] = -0.2;
    sample.T_base_tool.translation() = f.tool;
    sample.separation = f.separation;
    EyeMasks fresh;
    masker.build(pinhole(), T_cam_board, hand, sample, kept);
    masker.build(pinhole(), T_cam_board, hand, sample, fresh);
    ASSERT_GT(cv::countNonZero(fresh.repaint), f.valid ? 100 : 0) << "frame " << i;
    // The work rectangle leaves nothing out: the algebra over the whole image agrees.
    cv::Mat grown, CH, R, O, B, front;
    if (!hand.empty()) {
      cv::dilate(hand, grown, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
      shiftMask(hand, fresh.shiftPx, CH);
    }
    handInFront(CH, fresh.notHandle, front);
    removalMask(fresh.device, grown, R);
    overlayMask(fresh.virtualGraphics.empty() ? cv::Mat() : (fresh.handle | fresh.notHandle), front, O);
    repaintMask(R, O, B);
    EXPECT_TRUE(same(fresh.removal, R) && same(fresh.repaint, B)) << "frame " << i;
    EXPECT_TRUE(same(fresh.overlay, O)) << "frame " << i;
    shifted += fresh.shiftPx.norm() > 2 ? 1 : 0;
    const std::vector<std::pair<const char*, cv::Mat EyeMasks::*>> masks = {
        {"device", &EyeMasks::device}, {"handle", &EyeMasks::handle}, {"notHandle", &EyeMasks::notHandle},
        {"virtualGraphics", &EyeMasks::virtualGraphics}, {"correctedHand", &EyeMasks::correctedHand},
        {"handFront", &EyeMasks::handFront}, {"removal", &EyeMasks::removal}, {"overlay", &EyeMasks::overlay},
        {"repaint", &EyeMasks::repaint}};
    for (const auto& [name, member] : masks) {
      const cv::Mat &a = kept.*member, &b = fresh.*member;
      EXPECT_EQ(a.empty(), b.empty()) << name << ", frame " << i;
      if (!a.empty() && !b.empty()) {
        EXPECT_TRUE(same(a, b)) << name << ", frame " << i;
      }
    }
  }
  EXPECT_GE(shifted, 2) << "the frames with S move the hand";
}

TEST(DeviceMask, TheInflatedModelCoversTheUninflatedOneAndAnInvalidSampleNothing) {
  KinematicChain chain;
  chain.links.push_back({"column", {}, Eigen::Vector3d::UnitZ(), {0, 0, 0.1}, 0.01});
  chain.links.push_back({"arm", {}, -Eigen::Vector3d::UnitX(), {0, -0.1, 0}, 0.01});
  DeviceModel model;
  model.chain = chain;
  model.inflateM = 0, model.inflatePx = 0;
  Eigen::Isometry3d T_cam_board = Eigen::Isometry3d::Identity();
  T_cam_board.linear() = Eigen::AngleAxisd(-2.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T_cam_board.translation() = Eigen::Vector3d(0, 0.05, 0.5);
  HapticSample sample;
  sample.valid = true;
  cv::Mat plain, inflated;
  DeviceMasker(model).render(pinhole(), T_cam_board, sample, plain);
  model.inflateM = 0.004, model.inflatePx = 2;
  DeviceMasker(model).render(pinhole(), T_cam_board, sample, inflated);
  ASSERT_GT(cv::countNonZero(plain), 500);
  EXPECT_EQ(cv::countNonZero(plain & ~inflated), 0);
  EXPECT_GT(cv::countNonZero(inflated), cv::countNonZero(plain) * 1.2);
  sample.valid = false;
  DeviceMasker(model).render(pinhole(), T_cam_board, sample, plain);
  EXPECT_EQ(cv::countNonZero(plain), 0);
}

}  // namespace
}  // namespace imp::vhmr
