#pragma once
// The room behind the desk (scenario `background:`), as in dissertation Fig. 3.6: a
// wooden desk top, a back wall with pictures, boxes on the desk and a shelf of books -
// every surface textured from the scenario's seed, so that image-based rendering of
// the background has edges, print and depth to reproduce. Without `background:` the
// desk is the flat `desk_color_rgb` as before.
//
//   background:
//     desk: {size: [1.6, 1.0], center: [0, 0.05], color_rgb: [150, 112, 76], grain: 1}
//     floor_color_rgb: [58, 58, 62]          # beyond the desk's edges
//     wall: {y: 0.45, width: 1.6, height: 0.7, color_rgb: [206, 200, 188], pictures: 3}
//     boxes: [{position: [0.33, 0.28, 0], rpy_deg: [0, 0, -20], size: [0.16, 0.12, 0.11],
//              color_rgb: [185, 40, 35]}]
//     shelf: {position: [-0.36, 0.37, 0], width: 0.46, depth: 0.12, height: 0.32,
//             books: 11, color_rgb: [120, 84, 50]}
//
// Board frame, metres: box and shelf positions are the centre of their bottom face.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "hal/param_tree.hpp"
#include "sim_devices/procedural_textures.hpp"

namespace imp::sim {

// A rectangle [0, w] x [0, h] of its frame's xy plane, seen from +z, textured.
struct TexturedPlane {
  Eigen::Isometry3d T_board_plane = Eigen::Isometry3d::Identity();
  Eigen::Vector2d size = Eigen::Vector2d::Zero();
  cv::Mat texture;  // BGR, row 0 along y = size.y
};

// A box standing on its bottom face (origin at its centre, z up). Its front (-y) and
// top faces may carry a texture; the other faces are flat `color`, shaded.
struct SceneBox {
  Eigen::Isometry3d T_board_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Rgb color{128, 128, 128};
  cv::Mat front, top;  // empty: flat colour
};

struct SceneBackground {
  bool present = false;
  Rgb floorColor{58, 58, 62};
  TexturedPlane desk;
  bool hasWall = false;
  TexturedPlane wall;
  std::vector<SceneBox> boxes;  // the boxes on the desk, the shelf's boards and its books

  static Result<SceneBackground> parse(const ParamNode& node, std::uint64_t seed);
};

}  // namespace imp::sim
