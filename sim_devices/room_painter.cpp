#include "sim_devices/room_painter.hpp"

#include <algorithm>

namespace imp::sim {
namespace {

struct Face {
  Eigen::Isometry3d T_box_rect;
  Eigen::Vector2d size;
};

Eigen::Isometry3d rectFrame(const Eigen::Vector3d& origin, const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() << x, y, x.cross(y);
  t.translation() = origin;
  return t;
}

// Front (-y), back, left, right, top; each rect's +z is the outward normal.
std::array<Face, 5> boxFaces(const Eigen::Vector3d& size) {
  const double hx = size.x() / 2, hy = size.y() / 2, h = size.z();
  const Eigen::Vector3d ux = Eigen::Vector3d::UnitX(), uy = Eigen::Vector3d::UnitY(), uz = Eigen::Vector3d::UnitZ();
  return {{{rectFrame({-hx, -hy, 0}, ux, uz), {size.x(), h}},
           {rectFrame({hx, hy, 0}, -ux, uz), {size.x(), h}},
           {rectFrame({-hx, hy, 0}, -uy, uz), {size.y(), h}},
           {rectFrame({hx, -hy, 0}, uy, uz), {size.y(), h}},
           {rectFrame({-hx, -hy, h}, ux, uy), {size.x(), size.y()}}}};
}

void paintFaces(const Eigen::Isometry3d& T_cam_box, const Eigen::Matrix3d& R_board_box, const Eigen::Vector3d& size,
                const Rgb& colour, const cv::Mat* front, const cv::Mat* top, CanvasPainter& painter) {
  const std::array<Face, 5> faces = boxFaces(size);
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const Face& f = faces[i];
    const double gain = lambertShade(R_board_box * f.T_box_rect.linear().col(2));
    const cv::Mat* texture = i == 0 ? front : (i == 4 ? top : nullptr);
    if (texture != nullptr && !texture->empty())
      painter.texturedRect(T_cam_box * f.T_box_rect, f.size, *texture, gain);
    else
      painter.flatRect(T_cam_box * f.T_box_rect, f.size, bgrScalar(colour, gain));
  }
}

double depthOf(const Eigen::Isometry3d& T_cam_world, const Eigen::Vector3d& pointWorld) {
  return (T_cam_world * pointWorld).z();
}

// Capsule ends of link `i` in the board frame; the base column rises from the block's top.
std::pair<Eigen::Vector3d, Eigen::Vector3d> linkEnds(const SceneArm& arm, const ArmPose& pose, std::size_t i) {
  const HapticLink& link = arm.chain.links[i];
  const Eigen::Vector3d start = i == 0 ? Eigen::Vector3d(0, 0, arm.blockSize.z()) : Eigen::Vector3d::Zero();
  return {pose.T_board_link[i] * start, pose.T_board_link[i] * link.end};
}

}  // namespace

cv::Scalar bgrScalar(const Rgb& rgb, double gain) { return cv::Scalar(rgb[2] * gain, rgb[1] * gain, rgb[0] * gain); }

void paintDeskAndWall(const SceneBackground& room, const Eigen::Isometry3d& T_cam_world, CanvasPainter& painter) {
  painter.texturedRect(T_cam_world * room.desk.T_board_plane, room.desk.size, room.desk.texture, 1.0);
  if (room.hasWall) painter.texturedRect(T_cam_world * room.wall.T_board_plane, room.wall.size, room.wall.texture, 1.0);
}

void paintBox(const SceneBox& box, const Eigen::Isometry3d& T_cam_world, CanvasPainter& painter) {
  paintFaces(T_cam_world * box.T_board_box, box.T_board_box.linear(), box.size, box.color, &box.front, &box.top,
             painter);
}

void paintArmPart(const SceneArm& arm, const ArmPose& pose, int part, const Eigen::Isometry3d& T_cam_world,
                  CanvasPainter& painter) {
  if (part == 0) {
    // The block stands still under the yawing column.
    paintFaces(T_cam_world * arm.T_board_base, arm.T_board_base.linear(), arm.blockSize, arm.color, nullptr, nullptr,
               painter);
    return;
  }
  const std::size_t i = static_cast<std::size_t>(part - 1);
  const auto [a, b] = linkEnds(arm, pose, i);
  const bool stylus = i + 1 == arm.chain.links.size();
  const cv::Scalar colour = stylus ? bgrScalar(arm.stylusColor, 0.95) : bgrScalar(arm.color, 1.0 + 0.08 * part);
  painter.capsule(T_cam_world * a, T_cam_world * b, arm.chain.links[i].radius, colour);
}

void sortSolids(const Scene& scene, const ArmPose* pose, const Eigen::Isometry3d& T_cam_world,
                std::vector<Solid>& out) {
  out.clear();
  const auto& boxes = scene.background.boxes;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    out.push_back({Solid::Kind::Box, static_cast<int>(i),
                   depthOf(T_cam_world, boxes[i].T_board_box * Eigen::Vector3d(0, 0, boxes[i].size.z() / 2))});
  if (scene.prototype.present)
    out.push_back({Solid::Kind::Prototype, 0,
                   depthOf(T_cam_world, scene.prototype.T_board_prototype *
                                            Eigen::Vector3d(0, 0, -scene.prototype.bodySize.z() / 2))});
  if (scene.arm.present && pose != nullptr && pose->T_board_link.size() == scene.arm.chain.links.size()) {
    out.push_back({Solid::Kind::ArmPart, 0,
                   depthOf(T_cam_world, scene.arm.T_board_base * Eigen::Vector3d(0, 0, scene.arm.blockSize.z() / 2))});
    for (std::size_t i = 0; i < pose->T_board_link.size(); ++i) {
      const auto [a, b] = linkEnds(scene.arm, *pose, i);
      out.push_back({Solid::Kind::ArmPart, static_cast<int>(i + 1), depthOf(T_cam_world, (a + b) / 2)});
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const Solid& x, const Solid& y) { return x.depth > y.depth; });
}

}  // namespace imp::sim
