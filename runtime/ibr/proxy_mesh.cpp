#include "runtime/ibr/proxy_mesh.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

#include "runtime/core/geometry_params.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp::ibr {
namespace {

constexpr double kWeldM = 1e-6;  // samples this close are one vertex (shared edges)

// Builds the mesh, welding vertices that coincide so that neighbouring planes and the
// faces of a box share their edges (the one-triangle ring crosses them).
class MeshBuilder {
 public:
  std::uint32_t vertex(const Eigen::Vector3d& p) {
    const auto key = std::make_tuple(std::llround(p.x() / kWeldM), std::llround(p.y() / kWeldM),
                                     std::llround(p.z() / kWeldM));
    auto [it, added] = index_.emplace(key, static_cast<std::uint32_t>(mesh.vertices.size()));
    if (added) mesh.vertices.push_back(p);
    return it->second;
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (a != b && b != c && a != c) mesh.triangles.push_back({a, b, c});
  }
  ProxyMesh mesh;

 private:
  std::map<std::tuple<long long, long long, long long>, std::uint32_t> index_;
};

int steps(double length, double spacing) {
  return spacing > 0 ? std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9))) : 1;
}

void samplePlane(const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double spacing,
                 MeshBuilder& out) {
  const int nu = steps(u.norm(), spacing), nv = steps(v.norm(), spacing);
  auto at = [&](int i, int j) { return out.vertex(origin + u * (double(i) / nu) + v * (double(j) / nv)); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      out.triangle(a, b, c);
      out.triangle(a, c, d);
    }
}

// A triangle cut into n^2 on its barycentric grid; n keeps the legs within the spacing
// (a plane cell's diagonal, spacing * sqrt 2, is not cut again).
void sampleTriangle(const std::array<Eigen::Vector3d, 3>& t, double spacing, MeshBuilder& out) {
  const double longest = std::max({(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()});
  const int n = steps(longest, spacing * std::sqrt(2.0));
  auto at = [&](int i, int j) { return out.vertex(t[0] + (t[1] - t[0]) * (double(i) / n) + (t[2] - t[0]) * (double(j) / n)); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i + j < n; ++i) {
      out.triangle(at(i, j), at(i + 1, j), at(i, j + 1));
      if (i + j + 1 < n) out.triangle(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
    }
}

Status parsePlanes(const ParamNode& list, double spacing, MeshBuilder& out) {
  if (!list.isList()) return list.error("expected a list of {name, origin, u, v}");
  for (const ParamNode& item : list.items()) {
    if (auto s = item.checkKeys({"name", "origin", "u", "v"}); !s) return s;
    auto origin = config::parseVector3(item, "origin");
    auto u = config::parseVector3(item, "u");
    auto v = config::parseVector3(item, "v");
    for (const auto* r : {&origin, &u, &v})
      if (!*r) return std::unexpected(r->error());
    if (u->cross(*v).norm() < 1e-9) return item.error("u and v span no plane");
    samplePlane(*origin, *u, *v, spacing, out);
  }
  return {};
}

Status parseBoxes(const ParamNode& list, double spacing, MeshBuilder& out) {
  if (!list.isList()) return list.error("expected a list of {name, position, rpy_deg, size}");
  for (const ParamNode& item : list.items()) {
    if (auto s = item.checkKeys({"name", "position", "rpy_deg", "size"}); !s) return s;
    auto box = config::parsePlacedBox(item);
    if (!box) return std::unexpected(box.error());
    const Eigen::Matrix3d r = box->pose.linear();
    const Eigen::Vector3d x = r.col(0) * box->size.x(), y = r.col(1) * box->size.y(), z = r.col(2) * box->size.z();
    const Eigen::Vector3d o = box->pose.translation() - x / 2 - y / 2;  // bottom corner
    samplePlane(o, x, z, spacing, out);          // front (-y)
    samplePlane(o + y, x, z, spacing, out);      // back
    samplePlane(o, y, z, spacing, out);          // left
    samplePlane(o + x, y, z, spacing, out);      // right
    samplePlane(o + z, x, y, spacing, out);      // top
  }
  return {};
}

Status parseMesh(const ParamNode& node, double spacing, MeshBuilder& out) {
  if (auto s = node.checkKeys({"vertices", "triangles"}); !s) return s;
  auto vertexList = node.at("vertices");
  if (!vertexList) return std::unexpected(vertexList.error());
  auto triangleList = node.at("triangles");
  if (!triangleList) return std::unexpected(triangleList.error());
  std::vector<Eigen::Vector3d> vertices;
  for (const ParamNode& v : (*vertexList)->items()) {
    auto xyz = v.asNumbers(3);
    if (!xyz) return std::unexpected(xyz.error());
    vertices.emplace_back((*xyz)[0], (*xyz)[1], (*xyz)[2]);
    if (spacing == 0) out.vertex(vertices.back());  // unsampled: keep the file's numbering
  }
  for (const ParamNode& t : (*triangleList)->items()) {
    auto ijk = t.asNumbers(3);
    if (!ijk) return std::unexpected(ijk.error());
    std::array<Eigen::Vector3d, 3> corners;
    for (int k = 0; k < 3; ++k) {
      const double i = (*ijk)[k];
      if (i < 0 || i >= static_cast<double>(vertices.size()) || i != std::floor(i))
        return t.error("vertex index " + std::to_string(i) + " is not one of the " + std::to_string(vertices.size()) +
                       " vertices");
      corners[k] = vertices[static_cast<std::size_t>(i)];
    }
    sampleTriangle(corners, spacing, out);
  }
  return {};
}

}  // namespace

Result<ProxyMesh> ProxyMesh::parse(const ParamNode& node) {
  if (!node.isMap()) return node.error("expected a proxy map {spacing, planes, boxes, mesh}");
  if (auto s = node.checkKeys({"spacing", "planes", "boxes", "mesh"}); !s) return std::unexpected(s.error());
  const bool sampled = node.has("planes") || node.has("boxes");
  auto spacing = node.getOr<double>("spacing", 0.0);
  if (!spacing) return std::unexpected(spacing.error());
  if (*spacing < 0 || (sampled && *spacing <= 0))
    return node.find("spacing") ? node.find("spacing")->error("must be > 0 (metres between samples)")
                                : node.error("planes and boxes need `spacing` (metres between samples)");
  MeshBuilder builder;
  builder.mesh.spacing = *spacing;
  if (const ParamNode* planes = node.find("planes"))
    if (auto s = parsePlanes(*planes, *spacing, builder); !s) return std::unexpected(s.error());
  if (const ParamNode* boxes = node.find("boxes"))
    if (auto s = parseBoxes(*boxes, *spacing, builder); !s) return std::unexpected(s.error());
  if (const ParamNode* mesh = node.find("mesh"))
    if (auto s = parseMesh(*mesh, *spacing, builder); !s) return std::unexpected(s.error());
  if (builder.mesh.triangles.empty()) return node.error("the proxy has no surface: give planes, boxes or a mesh");
  return std::move(builder.mesh);
}

Result<ProxyMesh> ProxyMesh::load(const std::string& path) {
  auto file = config::loadYaml(path);
  if (!file) return std::unexpected(file.error());
  const ParamNode* proxy = file->find("proxy");
  return parse(proxy != nullptr ? *proxy : *file);
}

std::string ProxyMesh::toYaml() const {
  std::string out = "# The sampled geometric proxy (dissertation 3.2.2), board frame, metres: " +
                    std::to_string(vertices.size()) + " vertices, " + std::to_string(triangles.size()) +
                    " triangles.\n# Already sampled (spacing " + std::to_string(spacing) +
                    " m): read back as it is.\nspacing: 0\nmesh:\n  vertices:\n";
  char line[96];
  for (const Eigen::Vector3d& v : vertices) {
    std::snprintf(line, sizeof line, "    - [%.6f, %.6f, %.6f]\n", v.x(), v.y(), v.z());
    out += line;
  }
  out += "  triangles:\n";
  for (const auto& t : triangles) {
    std::snprintf(line, sizeof line, "    - [%u, %u, %u]\n", t[0], t[1], t[2]);
    out += line;
  }
  return out;
}

}  // namespace imp::ibr
