#pragma once
// Which proxy triangles the IBR draws for a removal mask (dissertation §6.6.3): the
// "IBR-subset" - every triangle with a vertex inside the mask, and every triangle the
// mask reaches into without covering a vertex (a thin stylus across a large triangle) -
// plus a one-triangle ring around it, over which the synthetic background fades into
// the live image: its vertices on the subset have alpha 1, its outer vertices 0.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hal/image.hpp"
#include "runtime/ibr/proxy_mesh.hpp"

namespace imp::ibr {

// The mask coarsened to square cells: a cell is set when any of its pixels is. The
// triangle tests run on cells, so a mask costs one pass over its bytes.
class MaskGrid {
 public:
  void build(const ImageView& mask, int cellPx);
  bool setAt(const Eigen::Vector2d& px) const;  // the cell holding pixel px
  bool any() const { return count_ > 0; }
  int cellPx() const { return cell_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  bool cell(int cx, int cy) const { return cells_[static_cast<std::size_t>(cy) * cols_ + cx] != 0; }
  // The set cells' bounding box, in cells (inclusive); empty when none is set.
  int minX = 0, minY = 0, maxX = -1, maxY = -1;

 private:
  int cell_ = 8, cols_ = 0, rows_ = 0;
  std::size_t count_ = 0;
  std::vector<std::uint8_t> cells_;
};

struct ProjectedVertex {
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  // distorted pixel in the current view
  bool inFront = false;                          // in front of the near plane
};

struct DrawSet {
  std::vector<std::uint32_t> triangles;  // the subset first, then the ring
  std::size_t core = 0;                  // how many of them are the subset
  std::vector<float> alpha;              // per proxy vertex: 1 on the subset, else 0
  std::vector<std::uint8_t> isCore;      // per proxy triangle (kept to reuse its memory)
};

// The triangles to draw. `grid` null: every triangle in front, all alpha 1 (the whole
// background, no ring).
void selectTriangles(const ProxyMesh& mesh, const std::vector<ProjectedVertex>& projected, const MaskGrid* grid,
                     DrawSet& out);

}  // namespace imp::ibr
