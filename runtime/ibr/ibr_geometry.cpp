#include "runtime/ibr/ibr_geometry.hpp"

#include "hal/clock.hpp"
#include "runtime/core/lens_model.hpp"

namespace imp::ibr {

int IbrGeometry::sourceOf(std::uint32_t vertex, const Eigen::Vector3d& eye, std::span<const SourceView> sources) {
  int& c = chosen_[vertex];
  if (c == -2) c = chooseSource(mesh_.vertices[vertex], eye, sources, settings_.sourceMarginPx);
  return c;
}

void IbrGeometry::emitTriangle(const std::array<std::uint32_t, 3>& t, const std::array<int, 3>& src,
                               std::span<const SourceView> sources) {
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& X = mesh_.vertices[t[k]];
    IbrCorner c{};
    for (int i = 0; i < 3; ++i) {
      c.position[i] = static_cast<float>(X[i]);
      c.weight[i] = i == k ? 1.0f : 0.0f;
    }
    c.alpha = draw_.alpha[t[k]];
    for (int j = 0; j < 3; ++j) {
      const SourceView& s = sources[static_cast<std::size_t>(src[j])];
      const Eigen::Vector3d p = s.T_cam_board * X;
      for (int i = 0; i < 3; ++i) c.inSource[j][i] = static_cast<float>(p[i]);
      c.source[j] = src[j] * 2 + s.eye;
    }
    corners_.push_back(c);
  }
}

void IbrGeometry::build(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& T_cam_board,
                        const ImageView& removalMask, std::span<const SourceView> sources, IbrStats& stats) {
  const TimestampNs t0 = monotonicNowNs();
  stats = {};
  projected_.resize(mesh_.vertices.size());
  for (std::size_t i = 0; i < mesh_.vertices.size(); ++i) {
    const Eigen::Vector3d p = T_cam_board * mesh_.vertices[i];
    projected_[i].inFront = p.z() >= settings_.nearM;
    projected_[i].px = projected_[i].inFront ? calibration::projectDistorted(intrinsics, p) : Eigen::Vector2d::Zero();
  }
  const bool masked = removalMask.data != nullptr;
  if (masked) grid_.build(removalMask, settings_.maskCellPx);
  selectTriangles(mesh_, projected_, masked ? &grid_ : nullptr, draw_);
  stats.coreTriangles = draw_.core;
  stats.ringTriangles = draw_.triangles.size() - draw_.core;
  chosen_.assign(mesh_.vertices.size(), -2);
  corners_.clear();
  const Eigen::Vector3d eye = T_cam_board.inverse().translation();
  for (std::uint32_t index : draw_.triangles) {
    const auto& t = mesh_.triangles[index];
    std::array<int, 3> src{};
    for (int k = 0; k < 3; ++k) src[k] = sources.empty() ? -1 : sourceOf(t[k], eye, sources);
    // A vertex no source sees borrows a neighbour's camera within the triangle.
    int any = -1;
    for (int s : src) any = s >= 0 ? s : any;
    if (any < 0) {
      stats.unseenVertices += 3;
      continue;
    }
    for (int& s : src)
      if (s < 0) s = any, ++stats.unseenVertices;
    emitTriangle(t, src, sources);
    ++stats.drawnTriangles;
  }
  stats.cpuMs = nsToSeconds(monotonicNowNs() - t0) * 1e3;
}

}  // namespace imp::ibr
