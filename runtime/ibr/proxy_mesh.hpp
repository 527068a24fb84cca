#pragma once
// The geometric proxy of the background (dissertation §3.2.2): a rough model of the
// scene behind the device - planes for the desk and the walls, average-depth planes for
// irregular things, boxes - sampled as one regular triangle mesh. Its vertices are the
// "geometry vertexes" of §3.2.3 that each pick a captured camera; its triangles carry
// the blend field (§3.2.4), fixed once here, so no triangulation happens per frame.
//
//   spacing: 0.05                                   # metres between samples
//   planes: [{name: desk, origin: [x, y, z], u: [x, y, z], v: [x, y, z]}]   # corner + edges
//   boxes:  [{name: box, position: [x, y, z], rpy_deg: [r, p, y], size: [x, y, z]}]
//   mesh:   {vertices: [[x, y, z], ...], triangles: [[i, j, k], ...]}   # subdivided to spacing
//
// Board frame (the tracker's world), metres. A box is its bottom-face centre; its five
// faces other than the bottom are sampled.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"

namespace imp::ibr {

struct ProxyMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  double spacing = 0;

  // The proxy section (a map with the keys above); errors name file, line and key.
  static Result<ProxyMesh> parse(const ParamNode& node);
  // A YAML file holding that map (top level or under `proxy:`).
  static Result<ProxyMesh> load(const std::string& path);
  // The sampled mesh as a proxy file (`mesh:` only) that parse() reads back as it is.
  std::string toYaml() const;
};

}  // namespace imp::ibr
