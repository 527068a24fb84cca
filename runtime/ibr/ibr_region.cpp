#include "runtime/ibr/ibr_region.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace imp::ibr {
namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

bool insideTriangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& p) {
  const double d0 = cross2(a, b, p), d1 = cross2(b, c, p), d2 = cross2(c, a, p);
  const bool anyNeg = d0 < 0 || d1 < 0 || d2 < 0, anyPos = d0 > 0 || d1 > 0 || d2 > 0;
  return !(anyNeg && anyPos);  // either winding
}

// The triangle meets a set cell: a vertex lies in one, or a set cell's corner lies in
// the triangle (with triangles larger than cells, what that misses is an edge clipping
// a cell's corner region, which the ring then covers).
bool touches(const MaskGrid& grid, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  if (grid.setAt(a) || grid.setAt(b) || grid.setAt(c)) return true;
  const double cell = grid.cellPx();
  auto toCell = [&](double px) { return static_cast<int>(std::floor((px + 0.5) / cell)); };
  const int x0 = std::max(grid.minX, toCell(std::min({a.x(), b.x(), c.x()})));
  const int x1 = std::min(grid.maxX, toCell(std::max({a.x(), b.x(), c.x()})));
  const int y0 = std::max(grid.minY, toCell(std::min({a.y(), b.y(), c.y()})));
  const int y1 = std::min(grid.maxY, toCell(std::max({a.y(), b.y(), c.y()})));
  for (int cy = y0; cy <= y1; ++cy)
    for (int cx = x0; cx <= x1; ++cx) {
      if (!grid.cell(cx, cy)) continue;
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d corner((cx + (k & 1)) * cell - 0.5, (cy + (k >> 1)) * cell - 0.5);
        if (insideTriangle(a, b, c, corner)) return true;
      }
    }
  return false;
}

}  // namespace

void MaskGrid::build(const ImageView& mask, int cellPx) {
  cell_ = std::max(1, cellPx);
  cols_ = (mask.width + cell_ - 1) / cell_;
  rows_ = (mask.height + cell_ - 1) / cell_;
  cells_.assign(static_cast<std::size_t>(cols_) * rows_, 0);
  count_ = 0;
  minX = cols_, minY = rows_, maxX = -1, maxY = -1;
  for (int y = 0; y < mask.height; ++y) {
    const std::uint8_t* row = mask.row(y);
    std::uint8_t* cells = &cells_[static_cast<std::size_t>(y / cell_) * cols_];
    for (int cx = 0; cx < cols_; ++cx) {
      if (cells[cx]) continue;
      const int x0 = cx * cell_, n = std::min(cell_, mask.width - x0);
      if (std::find_if(row + x0, row + x0 + n, [](std::uint8_t v) { return v != 0; }) == row + x0 + n) continue;
      cells[cx] = 1;
      ++count_;
      const int cy = y / cell_;
      minX = std::min(minX, cx), maxX = std::max(maxX, cx), minY = std::min(minY, cy), maxY = std::max(maxY, cy);
    }
  }
}

bool MaskGrid::setAt(const Eigen::Vector2d& px) const {
  const int cx = static_cast<int>(std::floor((px.x() + 0.5) / cell_));
  const int cy = static_cast<int>(std::floor((px.y() + 0.5) / cell_));
  return cx >= 0 && cy >= 0 && cx < cols_ && cy < rows_ && cell(cx, cy);
}

void selectTriangles(const ProxyMesh& mesh, const std::vector<ProjectedVertex>& projected, const MaskGrid* grid,
                     DrawSet& out) {
  out.triangles.clear();
  out.core = 0;
  out.alpha.assign(mesh.vertices.size(), grid == nullptr ? 1.0f : 0.0f);
  auto inFront = [&](const std::array<std::uint32_t, 3>& t) {
    return projected[t[0]].inFront && projected[t[1]].inFront && projected[t[2]].inFront;
  };
  std::vector<std::uint8_t>& core = out.isCore;
  core.assign(mesh.triangles.size(), 0);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    if (!inFront(t)) continue;
    if (grid != nullptr && (!grid->any() || !touches(*grid, projected[t[0]].px, projected[t[1]].px, projected[t[2]].px)))
      continue;
    core[i] = 1;
    out.triangles.push_back(static_cast<std::uint32_t>(i));
    for (std::uint32_t v : t) out.alpha[v] = 1.0f;
  }
  out.core = out.triangles.size();
  if (grid == nullptr) return;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {  // the ring: shares a vertex with the subset
    const auto& t = mesh.triangles[i];
    if (core[i] || !inFront(t)) continue;
    if (out.alpha[t[0]] > 0 || out.alpha[t[1]] > 0 || out.alpha[t[2]] > 0) out.triangles.push_back(static_cast<std::uint32_t>(i));
  }
}

}  // namespace imp::ibr
