#include "sim_devices/scene_grip.hpp"

#include <cmath>

namespace imp::sim {
namespace {

// Towards the participant's seat, board frame: the forearm leaves the wrist backwards and
// only slightly upwards, so it runs out of the bottom of the view, not into the lens.
const Eigen::Vector3d kTowardsSeat = Eigen::Vector3d(0, -1, 0.25).normalized();
constexpr double kWristLength = 0.065, kForearmLength = 0.30, kForearmRadius = 0.030;

}  // namespace

Status parseGrip(const ParamNode& node, SceneGrip& out) {
  out.present = true;
  if (node.isScalar()) {
    auto on = node.as<bool>();
    if (!on) return std::unexpected(on.error());
    out.present = *on;
    return {};
  }
  if (auto s = node.checkKeys({"color_rgb", "palm_radius", "from_m", "to_m"}); !s) return s;
  auto color = parseRgb(node, "color_rgb", out.color);
  if (!color) return std::unexpected(color.error());
  auto palm = positive(node, "palm_radius", out.palmRadius);
  if (!palm) return std::unexpected(palm.error());
  auto from = node.getOr<double>("from_m", out.gripFrom);
  if (!from) return std::unexpected(from.error());
  auto to = positive(node, "to_m", out.gripTo);
  if (!to) return std::unexpected(to.error());
  if (*from < 0 || *from + 0.01 > *to) return node.error("grip: needs 0 <= from_m and from_m + 0.01 <= to_m");
  out.color = *color;
  out.palmRadius = *palm;
  out.gripFrom = *from;
  out.gripTo = *to;
  return {};
}

std::array<GripPart, kGripParts> gripParts(const SceneGrip& grip, const Eigen::Isometry3d& T_board_tip,
                                           const Eigen::Vector3d& stylusUp) {
  // The handle's frame: up the stylus, a side across it, and the palm's side `n`, which
  // faces up (and, on this desk, the participant) for the stylus pointing down at them.
  const Eigen::Vector3d up = stylusUp.normalized();
  Eigen::Vector3d side = Eigen::Vector3d::UnitX();
  if (std::abs(side.dot(up)) > 0.9) side = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d n = side.cross(up).normalized();
  side = up.cross(n);
  auto at = [&](double along, double out, double across) {
    return T_board_tip * (up * along + n * out + side * across);
  };
  const double r = grip.palmRadius, lo = grip.gripFrom, hi = grip.gripTo, mid = (lo + hi) / 2;
  const double palmOut = 0.75 * r;  // the palm's axis off the stylus's: its flesh round the handle
  const Eigen::Vector3d wrist = at(mid, palmOut, 0) + kTowardsSeat * kWristLength;
  return {{
      {at(lo, palmOut, 0), at(hi, palmOut, 0), r, 0.82},                             // palm
      {at(hi - 0.004, 0.5 * r, 0.85 * r), at(hi + 0.016, 0.1 * r, -0.2 * r), 0.45 * r, 1.0},  // thumb
      {at(lo + 0.002, -0.1 * r, 0.9 * r), at(hi - 0.01, -0.2 * r, r), 0.45 * r, 0.92},        // fingers
      {at(mid, palmOut, 0), wrist, 1.1 * r, 0.86},                                   // wrist
      {wrist, wrist + kTowardsSeat * kForearmLength, kForearmRadius, 0.74},          // forearm
  }};
}

}  // namespace imp::sim
