#include <gtest/gtest.h>

#include "hal/param_tree.hpp"

namespace imp {
namespace {

ParamNode sample() {
  ParamNode root = ParamNode::map("rig.yaml", 1, "");
  ParamNode& cam = root.add("camera", ParamNode::map("rig.yaml", 2, "camera"));
  cam.add("fps", ParamNode::scalar("30", "rig.yaml", 3, "camera.fps"));
  cam.add("gain", ParamNode::scalar("fast", "rig.yaml", 4, "camera.gain"));
  ParamNode& list = cam.add("k", ParamNode::list("rig.yaml", 5, "camera.k"));
  for (const char* v : {"1", "2.5", "-3e-2"}) list.push(ParamNode::scalar(v, "rig.yaml", 5, "camera.k[]"));
  return root;
}

TEST(ParamTree, TypedAccessAndDefaults) {
  const ParamNode root = sample();
  const ParamNode& cam = *root.at("camera").value();
  EXPECT_EQ(cam.get<int>("fps").value(), 30);
  EXPECT_DOUBLE_EQ(cam.get<double>("fps").value(), 30.0);
  EXPECT_EQ(cam.getOr<int>("buffers", 4).value(), 4);
  auto k = cam.at("k").value()->asNumbers(3);
  ASSERT_TRUE(k);
  EXPECT_DOUBLE_EQ((*k)[2], -0.03);
}

TEST(ParamTree, ErrorsNameFileLineAndKey) {
  const ParamNode root = sample();
  const ParamNode& cam = *root.at("camera").value();
  auto gain = cam.get<double>("gain");
  ASSERT_FALSE(gain);
  EXPECT_EQ(gain.error().message, "rig.yaml:4: camera.gain: expected a number, got 'fast'");
  auto missing = cam.get<int>("buffers");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::NotFound);
  EXPECT_NE(missing.error().message.find("missing required key 'buffers'"), std::string::npos);
  auto wrongLength = cam.at("k").value()->asNumbers(2);
  ASSERT_FALSE(wrongLength);
  EXPECT_NE(wrongLength.error().message.find("expected 2 numbers, got 3"), std::string::npos);
}

TEST(ParamTree, UnknownKeysAreRejected) {
  const ParamNode root = sample();
  const ParamNode& cam = *root.at("camera").value();
  EXPECT_TRUE(cam.checkKeys({"fps", "gain", "k"}));
  auto s = cam.checkKeys({"fps", "k"});
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("rig.yaml:4: camera.gain: unknown key 'gain'"), std::string::npos);
}

TEST(ParamTree, IntegersRejectFractionsAndJunk) {
  EXPECT_FALSE(ParamNode::scalar("2.5", "f", 1, "x").as<int>());
  EXPECT_FALSE(ParamNode::scalar("12abc", "f", 1, "x").as<int>());
  EXPECT_FALSE(ParamNode::scalar("nan", "f", 1, "x").as<double>());
  EXPECT_TRUE(ParamNode::scalar("yes", "f", 1, "x").as<bool>().value());
  EXPECT_FALSE(ParamNode::scalar("maybe", "f", 1, "x").as<bool>());
}

}  // namespace
}  // namespace imp
