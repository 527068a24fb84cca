#pragma once
#include <array>
#include <string>

#include "hal/param_tree.hpp"
#include "runtime/tracking/apriltag_detector.hpp"

namespace imp::app {

// Index 0: AprilTag full frame, 1: AprilTag with ROI tracking, 2: OpenCV ArUco,
// 3: the baseline - AprilTag full frame with libapriltag's own min_white_black_diff (5).
constexpr int kDetectMethods = 4;
struct DetectBenchResult {
  std::array<double, kDetectMethods> msPerFrame{}, detectionRate{}, cornerErrP95{};
  int images = 0, eligible = 0;
  std::uint64_t roiFullFrames = 0, roiFallbacks = 0;
};

Result<DetectBenchResult> runDetectBench(const ParamNode& config, int frames,
                                         const tracking::DetectorSettings& detector);
std::string detectBenchJson(const DetectBenchResult& r);
std::string detectBenchTable(const DetectBenchResult& r);

}  // namespace imp::app
