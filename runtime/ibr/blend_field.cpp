#include "runtime/ibr/blend_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "runtime/core/lens_model.hpp"

namespace imp::ibr {
namespace {

constexpr double kNearM = 0.02;

bool sees(const SourceView& s, const Eigen::Vector3d& X, double marginPx) {
  const Eigen::Vector3d p = s.T_cam_board * X;
  if (p.z() < kNearM) return false;
  const CameraIntrinsics& in = *s.intrinsics;
  // Far outside the image the lens polynomial folds back: reject on the pinhole first.
  const Eigen::Vector2d n = p.head<2>() / p.z();
  const double fx = in.K(0, 0), fy = in.K(1, 1);
  if (std::abs(n.x()) > 2.0 * in.width / fx || std::abs(n.y()) > 2.0 * in.height / fy) return false;
  const Eigen::Vector2d px = calibration::projectDistorted(in, p);
  return px.x() >= marginPx - 0.5 && px.y() >= marginPx - 0.5 && px.x() <= in.width - 0.5 - marginPx &&
         px.y() <= in.height - 0.5 - marginPx;
}

}  // namespace

double rayAngle(const Eigen::Vector3d& X, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d da = (X - a).normalized(), db = (X - b).normalized();
  return std::atan2(da.cross(db).norm(), da.dot(db));
}

int chooseSource(const Eigen::Vector3d& X, const Eigen::Vector3d& eye, std::span<const SourceView> sources,
                 double marginPx) {
  const Eigen::Vector3d view = (X - eye).normalized();
  int best = -1;
  double bestCos = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const SourceView& s = sources[i];
    const Eigen::Vector3d ray = (X - s.centre()).normalized();
    const double c = ray.dot(view);  // largest cosine = smallest angle
    if (c > bestCos && sees(s, X, marginPx)) {
      bestCos = c;
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::vector<SourceWeight> blendWeights(const std::array<int, 3>& sources, const Eigen::Vector3d& bary) {
  std::vector<SourceWeight> out;
  for (int k = 0; k < 3; ++k) {
    auto it = std::find_if(out.begin(), out.end(), [&](const SourceWeight& w) { return w.source == sources[k]; });
    if (it != out.end())
      it->weight += bary[k];
    else
      out.push_back({sources[k], bary[k]});
  }
  std::sort(out.begin(), out.end(), [](const SourceWeight& a, const SourceWeight& b) { return a.source < b.source; });
  return out;
}

Eigen::Vector3f sourceColour(int source) {
  // HSV (hue, 0.85, 0.95) to RGB, as in the shader's palette().
  const float h = std::fmod(static_cast<float>(source) * 0.618034f, 1.0f) * 6.0f;
  const float s = 0.85f, v = 0.95f;
  auto channel = [&](float n) {
    const float k = std::fmod(n + h, 6.0f);
    return v - v * s * std::clamp(std::min(k, 4.0f - k), 0.0f, 1.0f);
  };
  return {channel(5.0f), channel(3.0f), channel(1.0f)};
}

}  // namespace imp::ibr
