#pragma once
// The camera blend field of dissertation §3.2.4: every geometry vertex takes one
// captured camera - the one whose ray to the vertex makes the smallest angle with the
// current viewing ray - with weight one, and the weights are interpolated inside each
// triangle. Plain numbers: the GL renderer and the tests share these functions.
#include <Eigen/Geometry>
#include <array>
#include <span>
#include <vector>

#include "hal/stereo_camera.hpp"

namespace imp::ibr {

// A captured image as the blend field sees it.
struct SourceView {
  Eigen::Isometry3d T_cam_board = Eigen::Isometry3d::Identity();
  const CameraIntrinsics* intrinsics = nullptr;
  int eye = 0;  // 0 left, 1 right: which intrinsics the image was taken with

  Eigen::Vector3d centre() const { return T_cam_board.inverse().translation(); }
};

// The source for proxy vertex X seen from `eye` (both board frame): among the sources
// that see X - in front of them and projected inside their image by at least
// `marginPx` - the one with the smallest angle between its ray to X and the ray from
// `eye`. -1 when none sees it.
int chooseSource(const Eigen::Vector3d& X, const Eigen::Vector3d& eye, std::span<const SourceView> sources,
                 double marginPx);

// The angle (radians) between the rays to X from `a` and from `b`.
double rayAngle(const Eigen::Vector3d& X, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

struct SourceWeight {
  int source = -1;
  double weight = 0;
};
// The blend at a point of a triangle whose vertices chose sources[0..2], at barycentric
// coordinates `bary`: W_a = {1,0,0}, W_b = {0,1,0}, W_c = {0,0,1} interpolated (the
// §3.2.5 shader), a source chosen by several vertices summing their shares. Sorted by
// source; weights sum to the sum of `bary`.
std::vector<SourceWeight> blendWeights(const std::array<int, 3>& sources, const Eigen::Vector3d& bary);

// The colour a source is drawn in on the blend field and the coverage map (Fig. 3.6,
// 6.1): hues a golden angle apart, so neighbouring captures differ. RGB in 0..1; the
// IBR shader computes the same.
Eigen::Vector3f sourceColour(int source);

}  // namespace imp::ibr
