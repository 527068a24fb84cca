#pragma once
// Dissertation §3.1.4 reproduced: a square marker on a spiral trajectory filling
// both views of a stereo rig (K = [3200 0 512; 0 3200 376; 0 0 1], 1024 x 768,
// cameras at x = -/+30 mm turned by Ry(-/+0.06)), corner noise uniform in +-5 px,
// many noise runs per position; translation and rotation error against distance
// for mono/stereo x linear/LM, and OpenCV's solvePnP (IPPE_SQUARE + RefineLM) on
// the same left-image corners as the baseline.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::bench {

struct TrackingBenchOptions {
  int positions = 500;      // along the spiral
  int runs = 20;            // noise draws per position
  double noisePx = 5.0;     // uniform in [-noise, +noise] per coordinate
  double markerSizeM = 0.08;
  double minDistanceM = 0.6, maxDistanceM = 2.2;
  double huberPx = 4.0;     // the tracker's default robust loss
  std::uint64_t seed = 1;
};

inline constexpr int kMethods = 5;
inline constexpr std::array<const char*, kMethods> kMethodNames = {"mono_linear", "mono_lm", "stereo_linear",
                                                                   "stereo_lm", "opencv"};

struct DistanceBin {
  double distanceM = 0;
  int samples = 0;
  std::array<double, kMethods> transErrMm{}, rotErrDeg{};  // means
  // The least-squares bound's mean translation error (pose_bound.hpp): mono, stereo.
  std::array<double, 2> boundTransMm{};
  int boundPositions = 0;
};

struct TrackingBenchResult {
  std::vector<DistanceBin> bins;
  std::array<double, kMethods> transErrMmAt2m{}, rotErrDegAt2m{}, timeUs{};
  std::array<double, 2> boundTransMmAt2m{};  // mono, stereo: what any least-squares pose can reach
  // The bound's stereo/mono ratio at 2 m for other marker edges (metres, ratio): the
  // gain grows as the marker shrinks against the 60 mm baseline.
  std::vector<std::pair<double, double>> boundRatioByMarkerSize;
  // LM runs that did not converge, raised their objective, or ended farther from the
  // truth than their linear start by more than 10 % of the distance.
  int divergences = 0;
  int notConverged = 0, endedFarther = 0;
  int poses = 0;        // poses solved per method
  int skippedPositions = 0;  // spiral positions where the marker left a view
};

Result<TrackingBenchResult> runTrackingBench(const TrackingBenchOptions& options,
                                             const std::function<void(int done, int total)>& progress = {});

std::string trackingBenchJson(const TrackingBenchResult& r);
std::string trackingBenchTable(const TrackingBenchResult& r);
// CSV (one row per distance bin) and the two figures (translation, rotation).
Status writeTrackingBenchFiles(const TrackingBenchResult& r, const std::string& dir);

}  // namespace imp::bench
