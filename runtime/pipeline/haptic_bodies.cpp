#include "runtime/pipeline/haptic_bodies.hpp"

#include "runtime/core/config_files.hpp"
#include "runtime/core/log.hpp"
#include "runtime/render/gltf_mesh.hpp"

namespace imp::pipeline {
namespace {

void addShape(render::MeshBuilder& builder, const haptics::Shape& s, const Eigen::Vector3f& colour) {
  const render::PartTag tag{render::PartKind::Plain, 0, colour};
  const Eigen::Matrix3d R = s.pose.linear();
  const Eigen::Vector3d c = s.pose.translation(), z = R.col(2);
  switch (s.kind) {
    case haptics::ShapeKind::Box: builder.box(c + z * s.size.z() / 2, R.col(0), R.col(1), s.size, tag); break;
    case haptics::ShapeKind::Sphere: builder.sphere(c, s.radius, tag); break;
    case haptics::ShapeKind::Cylinder: builder.cylinder(c - z * s.length / 2, z, s.radius, s.length, tag); break;
    case haptics::ShapeKind::Capsule:
      builder.cylinder(c - z * s.length / 2, z, s.radius, s.length, tag);
      builder.sphere(c - z * s.length / 2, s.radius, tag);
      builder.sphere(c + z * s.length / 2, s.radius, tag);
      break;
    case haptics::ShapeKind::Plane: break;  // only real objects are planes, and those are not drawn
  }
}

Result<render::Mesh> toolMesh(const haptics::ToolSpec& tool) {
  render::Mesh mesh;
  if (!tool.meshFile.empty() && tool.meshFile.rfind(config::kEmbeddedPrefix, 0) != 0) {
    auto body = render::loadGltfMesh(tool.meshFile);
    if (!body) return std::unexpected(body.error());
    mesh.append(*body, tool.T_tool_mesh);
    return mesh;
  }
  if (!tool.meshFile.empty())
    log::get("render")->info("the tool's glTF body ({}) is not on disk; the tool is drawn from its shapes", tool.meshFile);
  render::MeshBuilder builder(mesh);
  for (const haptics::Shape& s : tool.shapes) addShape(builder, s, tool.color);
  return mesh;
}

}  // namespace

Result<std::vector<render::Mesh>> HapticBodies::meshes(const haptics::Scene& scene) {
  std::vector<render::Mesh> out;
  auto tool = toolMesh(scene.tool);
  if (!tool) return std::unexpected(tool.error());
  out.push_back(std::move(*tool));
  for (const haptics::BodySpec& object : scene.objects) {
    render::Mesh mesh;
    render::MeshBuilder builder(mesh);
    haptics::Shape shape = object.shape;
    shape.pose = Eigen::Isometry3d::Identity();  // in the object's own frame: its pose comes per frame
    addShape(builder, shape, object.color);
    out.push_back(std::move(mesh));
  }
  return out;
}

void HapticBodies::update(const haptics::HapticFrame& frame, const Eigen::Isometry3d& T_camL_board,
                          const Eigen::Isometry3d& T_camR_camL) {
  count_ = frame.valid ? 1 + frame.objectCount : 0;
  for (int i = 0; i < count_; ++i) {
    const Eigen::Isometry3d& T_board_body = i == 0 ? frame.T_board_tool : frame.T_board_objects[static_cast<std::size_t>(i - 1)];
    const Eigen::Isometry3d left = T_camL_board * T_board_body;
    poses_[0][static_cast<std::size_t>(i)] = {i, left};
    poses_[1][static_cast<std::size_t>(i)] = {i, T_camR_camL * left};
  }
}

}  // namespace imp::pipeline
