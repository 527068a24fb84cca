#pragma once
// The simulated world: the desk with its tag board, the rapid prototype with its
// tags and controls, the gloved hand and the participant's head motion. Built from
// the product model (board and prototype, parsed once in runtime/core) and the
// run config's `scenario` section.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/haptic_device.hpp"
#include "hal/param_tree.hpp"
#include "runtime/core/product/product_model.hpp"
#include "sim_devices/scenario_values.hpp"
#include "sim_devices/scene_background.hpp"
#include "sim_devices/scene_grip.hpp"
#include "sim_devices/trajectory.hpp"

namespace imp::sim {

struct SceneTag {
  int id = 0;
  double size = 0;                 // edge of the black square, metres
  Eigen::Isometry3d T_board_tag;   // resolved to the board frame
  bool onPrototype = false;
};

// A control on the prototype's panel (z = 0 of the prototype frame).
struct SceneControl {
  enum class Shape { Rect, Circle };
  std::string id;
  Shape shape = Shape::Rect;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // rect: width, height; circle: diameter
  bool isKnob = false;
  bool contains(const Eigen::Vector2d& p) const;
};

struct ScenePrototype {
  bool present = false;  // a run config without `prototype:` has no box on the desk
  Eigen::Isometry3d T_board_prototype = Eigen::Isometry3d::Identity();
  Eigen::Vector3d bodySize = Eigen::Vector3d::Zero();  // the box hangs below the panel
  Rgb color{220, 220, 220};
  std::vector<SceneControl> controls;
  // Panel marks drawn on the physical prototype: LCD window and LEDs.
  std::vector<SceneControl> marks;
};

struct SceneHand {
  bool present = false;  // a scenario without `hand:` shows no hand
  Rgb color{40, 170, 70};
  double fingerRadius = 0.008;
  double fingerLength = 0.075;
  double palmRadius = 0.028;
  Eigen::Vector3d pointing = Eigen::Vector3d(0, 1, -1).normalized();  // board frame
  PointTrajectory fingertip = PointTrajectory::constant(Eigen::Vector3d(0.1, -0.15, 0.08));
};

// A printed chessboard (calibration target): `inner` corners per row and column,
// squares of `square` metres; its frame's origin is the first inner corner.
struct SceneChessboard {
  bool present = false;
  int cols = 0, rows = 0;
  double square = 0;
  Eigen::Isometry3d T_board_chess = Eigen::Isometry3d::Identity();
};

// The simulated haptic arm standing on the desk (`scenario.haptic.base: {position,
// rpy_deg}`, board frame; absent: no arm is drawn). Its links are the sim device's
// KinematicChain, posed each frame by the joint angles of the rig's shared arm.
struct SceneArm {
  bool present = false;
  Eigen::Isometry3d T_board_base = Eigen::Isometry3d::Identity();
  KinematicChain chain;
  Eigen::Vector3d blockSize{0.15, 0.17, 0.035};  // the heavy base under the yaw column, centred on it
  Rgb color{62, 66, 78};
  Rgb stylusColor{196, 198, 204};
  SceneGrip grip;  // `scenario.haptic.grip`: the gloved hand holding the stylus
};

// The arm's link frames in the board frame for one frame's joint angles.
struct ArmPose {
  std::vector<Eigen::Isometry3d> T_board_link;
  Eigen::Isometry3d T_board_tip = Eigen::Isometry3d::Identity();  // the stylus tip, as HapticState's
};

struct Scene {
  std::string family = "tag36h11";
  std::vector<SceneTag> tags;  // board tags first, then prototype tags
  ScenePrototype prototype;
  SceneHand hand;
  SceneChessboard chessboard;
  CameraTrajectory head;
  Rgb deskColor{96, 84, 72};
  SceneBackground background;  // `background:` of the scenario; absent: the flat desk colour
  SceneArm arm;
  std::uint64_t seed = 1;

  ArmPose armPose(const std::array<double, kMaxHapticJoints>& joints) const;

  // Fingertip position at time t, board frame.
  Eigen::Vector3d fingertipBoard(double t) const;
  // The control hit by the ray from `origin` through `through` (board frame), or "".
  std::string controlHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& through) const;

  // The product's board and prototype (either may be absent) and the `scenario` map
  // (with optional `hand`, `chessboard`, `background` and `haptic.base`).
  static Result<Scene> build(const product::ProductModel& product, const ParamNode& scenario);

  std::vector<product::Control> panelControls;  // the prototype's, in 3-D, for controlHit
};

}  // namespace imp::sim
