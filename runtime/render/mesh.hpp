#pragma once
// Triangle meshes in the prototype frame, as the compositor's one vertex format. Every
// vertex says what it belongs to (kind + part), so one draw call renders the whole
// product and the shaders switch LCD cells, LED colours, the knob's angle and the
// hovered control's highlight per vertex.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace imp::render {

enum class PartKind : int { Plain = 0, Control = 1, LcdPatch = 2, Led = 3, Knob = 4 };

struct Vertex {
  float pos[3];
  float normal[3];
  float uv[2];
  float color[3];  // 0..1
  float kind;      // PartKind
  float part;      // control index, LCD patch index or LED index
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
  void append(const Mesh& other, const Eigen::Isometry3d& transform = Eigen::Isometry3d::Identity());
};

struct PartTag {
  PartKind kind = PartKind::Plain;
  int part = 0;
  Eigen::Vector3f color = Eigen::Vector3f::Ones();
};

// Builders; `subdivisions` splits each face into n x n quads, because lens distortion
// is applied per vertex and straight edges must bend with it.
class MeshBuilder {
 public:
  explicit MeshBuilder(Mesh& mesh) : mesh_(mesh) {}
  // A rectangle at `center` spanning size.x along u and size.y along v, facing n = u x v.
  // uv (0,0) is at -u/2 +v/2 (top left as the participant reads the panel).
  void rect(const Eigen::Vector3d& center, const Eigen::Vector3d& u, const Eigen::Vector3d& v, const Eigen::Vector2d& size,
            const PartTag& tag, int subdivisions = 1);
  // A box from center - h*n .. center (its top face at center) with the given footprint.
  void box(const Eigen::Vector3d& topCenter, const Eigen::Vector3d& u, const Eigen::Vector3d& v, const Eigen::Vector3d& size,
           const PartTag& tag, int subdivisions = 1);
  // A closed cylinder standing on `base` along `axis`.
  void cylinder(const Eigen::Vector3d& base, const Eigen::Vector3d& axis, double radius, double height,
                const PartTag& tag, int segments = 32);
  void disc(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double radius, const PartTag& tag, int segments = 24);
  // A UV sphere (the haptic scene's balls and capsule caps).
  void sphere(const Eigen::Vector3d& center, double radius, const PartTag& tag, int segments = 16);

 private:
  std::uint32_t vertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, float u, float v, const PartTag& tag);
  Mesh& mesh_;
};

}  // namespace imp::render
