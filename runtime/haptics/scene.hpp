#pragma once
// The physics scene (a config/scenes/*.yaml file): the virtual tool the user holds
// through the device, the static counterparts of real objects (the desk, a box: contact
// with them is felt, §6.2; they are not drawn, the camera shows the real ones), and
// dynamic virtual objects (simulated and drawn). Board frame, metres, kilograms.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"

namespace imp::haptics {

enum class ShapeKind { Box, Sphere, Cylinder, Capsule, Plane };
const char* toString(ShapeKind kind);

// Cylinders and capsules run along their frame's z axis; a plane is {p : normal.p = offset}.
struct Shape {
  ShapeKind kind = ShapeKind::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full edge lengths
  double radius = 0;                               // sphere, cylinder, capsule
  double length = 0;                               // cylinder, capsule (capsule: between the caps' centres)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // in its body's frame (statics: board)
};

struct Material {
  double friction = 0.5;
  double restitution = 0.0;
};

struct ToolSpec {
  std::string name = "tool";
  double massKg = 0.1;
  // Both or neither: the centre of mass (tool frame) and the principal moments about it
  // along the tool's axes. Default: from the shapes at uniform density.
  std::optional<Eigen::Vector3d> centerOfMass, inertiaKgM2;
  double linearDamping = 0, angularDamping = 0;  // Bullet's, fraction of velocity lost per second
  Material material;
  std::vector<Shape> shapes;  // tool frame: its origin is the coupling point (the stylus tip)
  std::string meshFile;       // a glTF body to draw instead of the shapes; empty = the shapes
  Eigen::Isometry3d T_tool_mesh = Eigen::Isometry3d::Identity();
  Eigen::Vector3f color{0.7f, 0.7f, 0.75f};
};

struct BodySpec {
  std::string name;
  Shape shape;        // pose in the board frame
  double massKg = 0;  // 0: static
  Material material;
  Eigen::Vector3f color{0.8f, 0.3f, 0.2f};
};

struct Scene {
  std::string file;
  Eigen::Vector3d gravity{0, 0, -9.81};
  ToolSpec tool;
  std::vector<BodySpec> real;     // static counterparts of real objects
  std::vector<BodySpec> objects;  // dynamic virtual objects
};

// Every key checked; errors name the file, line and key (`tool.shapes[1].radius`).
Result<Scene> parseScene(const ParamNode& root);
Result<Scene> loadScene(const std::string& path);

}  // namespace imp::haptics
