#pragma once
// What the simulated camera draws besides the tags, the prototype and the hand: the
// room of scenario `background:` (desk, wall, boxes, shelf and books) and the haptic
// arm. Painter's order: the desk and the wall first (nothing on the desk is behind the
// wall), then every solid far to near by its centre's depth.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "sim_devices/canvas_painter.hpp"
#include "sim_devices/scene.hpp"
#include "sim_devices/scene_light.hpp"

namespace imp::sim {

cv::Scalar bgrScalar(const Rgb& rgb, double gain = 1.0);

// One solid to draw, with the camera depth it is sorted by.
struct Solid {
  enum class Kind { Box, ArmPart, Prototype };
  Kind kind = Kind::Box;
  int index = 0;  // the box, or the arm part (0 the base block, 1 + link index)
  double depth = 0;
};

// Their textures come shaded (scene_background.cpp).
void paintDeskAndWall(const SceneBackground& room, const Eigen::Isometry3d& T_cam_world, CanvasPainter& painter);
void paintBox(const SceneBox& box, const Eigen::Isometry3d& T_cam_world, CanvasPainter& painter);
void paintArmPart(const SceneArm& arm, const ArmPose& pose, int part, const Eigen::Isometry3d& T_cam_world,
                  CanvasPainter& painter);

// The room's boxes, the prototype and (with `pose`) the arm's parts, far to near.
void sortSolids(const Scene& scene, const ArmPose* pose, const Eigen::Isometry3d& T_cam_world,
                std::vector<Solid>& out);

}  // namespace imp::sim
