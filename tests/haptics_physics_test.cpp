// The physics world's penetration figure: how deep the tool reached into the counterparts
// of real objects (what the coupling must hold it out of) is kept apart from how deep it
// reached into a dynamic virtual object (which it may squeeze against the desk).
#include <gtest/gtest.h>

#include "runtime/core/yaml_loader.hpp"
#include "runtime/haptics/physics_world.hpp"
#include "runtime/haptics/scene.hpp"

namespace imp::haptics {
namespace {

std::unique_ptr<PhysicsWorld> worldOf(const std::string& yaml) {
  auto root = config::parseYaml(yaml, "physics_test_scene.yaml");
  EXPECT_TRUE(root) << root.error().message;
  auto scene = parseScene(*root);
  EXPECT_TRUE(scene) << scene.error().message;
  auto world = PhysicsWorld::create(*scene);
  EXPECT_TRUE(world) << world.error().message;
  return world ? std::move(*world) : nullptr;
}

constexpr const char* kTool = "gravity: [0, 0, 0]\ntool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.02}]}\n";

// The ball's centre 5 mm inside a box's top face: 5 mm deep, into whichever the box is.
TEST(PhysicsWorld, PenetrationIntoRealCounterpartsIsApartFromIntoVirtualObjects) {
  const Eigen::Isometry3d T_board_tool(Eigen::Translation3d(0, 0, 0.1 + 0.02 - 0.005));
  auto real = worldOf(std::string(kTool) + "real: [{name: box, shape: box, size: [0.2, 0.2, 0.2], position: [0, 0, 0]}]\n");
  ASSERT_TRUE(real);
  real->placeTool(T_board_tool);
  real->step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(real->toolPenetration().intoRealM, 0.005, 0.0015);
  EXPECT_EQ(real->toolPenetration().intoObjectsM, 0.0);

  auto objects = worldOf(std::string(kTool) +
                         "objects: [{name: crate, shape: box, size: [0.2, 0.2, 0.2], position: [0, 0, 0], mass_kg: 5}]\n");
  ASSERT_TRUE(objects);
  objects->placeTool(T_board_tool);
  objects->step(0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(objects->toolPenetration().intoObjectsM, 0.005, 0.0015);
  EXPECT_EQ(objects->toolPenetration().intoRealM, 0.0);
}

}  // namespace
}  // namespace imp::haptics
