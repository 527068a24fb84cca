#pragma once
// The CPU half of view-dependent texture mapping (dissertation §3.2.5): for one view,
// the proxy triangles to draw (ibr_region.hpp), each drawn vertex's source camera
// (blend_field.hpp), and per triangle corner what the shader interpolates - the corner's
// blend weight vector (W_a = {1,0,0} ...), its alpha across the ring, and the corner in
// the camera frames of the triangle's three sources (the homographies H_a, H_b, H_c of
// §3.2.5 as homogeneous coordinates, exact under perspective-correct interpolation).
#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <vector>

#include "hal/image.hpp"
#include "runtime/ibr/blend_field.hpp"
#include "runtime/ibr/ibr_region.hpp"
#include "runtime/ibr/proxy_mesh.hpp"

namespace imp::ibr {

// One triangle corner as the vertex shader reads it (tightly packed floats and ints).
struct IbrCorner {
  float position[3];       // board frame
  float weight[3];         // W of this corner: a unit vector
  float alpha;             // 1 on the IBR-subset, 0 on the ring's outer vertices
  float inSource[3][3];    // the corner in the camera frames of the triangle's three sources
  std::int32_t source[3];  // the triangle's three sources: layer * 2 + eye
};

struct IbrStats {
  std::size_t coreTriangles = 0;    // the IBR-subset
  std::size_t ringTriangles = 0;
  std::size_t drawnTriangles = 0;   // of those, with a source for at least one vertex
  std::size_t unseenVertices = 0;   // drawn triangles' vertices no source sees
  double cpuMs = 0;                 // selection, camera choice and the vertex stream
};

struct GeometrySettings {
  int maskCellPx = 8;         // the removal mask's cells (ibr_region.hpp)
  double sourceMarginPx = 1;  // a source sees a vertex this far inside its image
  double nearM = 0.02;
};

class IbrGeometry {
 public:
  IbrGeometry(ProxyMesh mesh, GeometrySettings settings) : mesh_(std::move(mesh)), settings_(settings) {}

  // The corners for the view from T_cam_board with `intrinsics`; `removalMask` empty:
  // the whole proxy in view, no ring.
  void build(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& T_cam_board, const ImageView& removalMask,
             std::span<const SourceView> sources, IbrStats& stats);

  const std::vector<IbrCorner>& corners() const { return corners_; }
  const ProxyMesh& mesh() const { return mesh_; }
  const DrawSet& drawSet() const { return draw_; }
  // Per proxy vertex: the chosen source, -1 when none sees it, -2 when not drawn.
  const std::vector<int>& chosen() const { return chosen_; }
  const std::vector<ProjectedVertex>& projected() const { return projected_; }

 private:
  int sourceOf(std::uint32_t vertex, const Eigen::Vector3d& eye, std::span<const SourceView> sources);
  void emitTriangle(const std::array<std::uint32_t, 3>& t, const std::array<int, 3>& src,
                    std::span<const SourceView> sources);

  ProxyMesh mesh_;
  GeometrySettings settings_;
  MaskGrid grid_;
  DrawSet draw_;
  std::vector<ProjectedVertex> projected_;
  std::vector<int> chosen_;
  std::vector<IbrCorner> corners_;
};

}  // namespace imp::ibr
