#include "runtime/render/mesh.hpp"

#include <cmath>

namespace imp::render {

void Mesh::append(const Mesh& other, const Eigen::Isometry3d& transform) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  const Eigen::Matrix3f r = transform.linear().cast<float>();
  const Eigen::Vector3f t = transform.translation().cast<float>();
  for (Vertex v : other.vertices) {
    const Eigen::Vector3f p = r * Eigen::Vector3f(v.pos[0], v.pos[1], v.pos[2]) + t;
    const Eigen::Vector3f n = (r * Eigen::Vector3f(v.normal[0], v.normal[1], v.normal[2])).normalized();
    for (int i = 0; i < 3; ++i) {
      v.pos[i] = p[i];
      v.normal[i] = n[i];
    }
    vertices.push_back(v);
  }
  for (std::uint32_t i : other.indices) indices.push_back(base + i);
}

std::uint32_t MeshBuilder::vertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, float u, float v,
                                  const PartTag& tag) {
  Vertex out{};
  for (int i = 0; i < 3; ++i) {
    out.pos[i] = static_cast<float>(p[i]);
    out.normal[i] = static_cast<float>(n[i]);
    out.color[i] = tag.color[i];
  }
  out.uv[0] = u;
  out.uv[1] = v;
  out.kind = static_cast<float>(tag.kind);
  out.part = static_cast<float>(tag.part);
  mesh_.vertices.push_back(out);
  return static_cast<std::uint32_t>(mesh_.vertices.size() - 1);
}

void MeshBuilder::rect(const Eigen::Vector3d& center, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                       const Eigen::Vector2d& size, const PartTag& tag, int subdivisions) {
  const int n = std::max(subdivisions, 1);
  const Eigen::Vector3d normal = u.cross(v).normalized();
  const auto first = static_cast<std::uint32_t>(mesh_.vertices.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double s = static_cast<double>(i) / n, t = static_cast<double>(j) / n;
      const Eigen::Vector3d p = center + (s - 0.5) * size.x() * u + (0.5 - t) * size.y() * v;
      vertex(p, normal, static_cast<float>(s), static_cast<float>(t), tag);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = first + j * (n + 1) + i, b = a + 1, c = a + (n + 1), d = c + 1;
      mesh_.indices.insert(mesh_.indices.end(), {a, c, b, b, c, d});
    }
}

void MeshBuilder::box(const Eigen::Vector3d& topCenter, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                      const Eigen::Vector3d& size, const PartTag& tag, int subdivisions) {
  const Eigen::Vector3d n = u.cross(v).normalized();
  const Eigen::Vector3d mid = topCenter - n * size.z() / 2;
  rect(topCenter, u, v, size.head<2>(), tag, subdivisions);                              // top
  rect(topCenter - n * size.z(), u, -v, size.head<2>(), tag, subdivisions);              // bottom
  rect(mid - v * size.y() / 2, u, n, {size.x(), size.z()}, tag, subdivisions);           // front
  rect(mid + v * size.y() / 2, -u, n, {size.x(), size.z()}, tag, subdivisions);          // back
  rect(mid + u * size.x() / 2, v, n, {size.y(), size.z()}, tag, subdivisions);           // right
  rect(mid - u * size.x() / 2, -v, n, {size.y(), size.z()}, tag, subdivisions);          // left
}

void MeshBuilder::disc(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double radius, const PartTag& tag,
                       int segments) {
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d x = a.unitOrthogonal(), y = a.cross(x);
  const std::uint32_t c = vertex(center, a, 0.5f, 0.5f, tag);
  for (int s = 0; s <= segments; ++s) {
    const double phi = 2 * M_PI * s / segments;
    vertex(center + radius * (std::cos(phi) * x + std::sin(phi) * y), a, 0.5f + 0.5f * std::cos(phi),
           0.5f - 0.5f * std::sin(phi), tag);
    if (s > 0) mesh_.indices.insert(mesh_.indices.end(), {c, c + s, c + s + 1});
  }
}

void MeshBuilder::cylinder(const Eigen::Vector3d& base, const Eigen::Vector3d& axis, double radius, double height,
                           const PartTag& tag, int segments) {
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d x = a.unitOrthogonal(), y = a.cross(x);
  const auto first = static_cast<std::uint32_t>(mesh_.vertices.size());
  for (int s = 0; s <= segments; ++s) {
    const double phi = 2 * M_PI * s / segments;
    const Eigen::Vector3d radial = std::cos(phi) * x + std::sin(phi) * y;
    vertex(base + radius * radial, radial, static_cast<float>(s) / segments, 1.0f, tag);
    vertex(base + radius * radial + height * a, radial, static_cast<float>(s) / segments, 0.0f, tag);
  }
  for (int s = 0; s < segments; ++s) {
    const std::uint32_t i = first + 2 * s;
    mesh_.indices.insert(mesh_.indices.end(), {i, i + 2, i + 1, i + 1, i + 2, i + 3});
  }
  disc(base + height * a, a, radius, tag, segments);
  disc(base, -a, radius, tag, segments);
}

void MeshBuilder::sphere(const Eigen::Vector3d& center, double radius, const PartTag& tag, int segments) {
  const int rings = std::max(segments / 2, 2);
  const auto first = static_cast<std::uint32_t>(mesh_.vertices.size());
  for (int r = 0; r <= rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      const Eigen::Vector3d n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      vertex(center + radius * n, n, static_cast<float>(s) / segments, static_cast<float>(r) / rings, tag);
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = first + r * (segments + 1) + s, b = a + 1, c = a + (segments + 1), d = c + 1;
      mesh_.indices.insert(mesh_.indices.end(), {a, c, b, b, c, d});
    }
}

}  // namespace imp::render
