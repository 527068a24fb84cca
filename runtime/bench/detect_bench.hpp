#pragma once
// `imp bench detect`: tag detection on simulated frames of the hot-mixer scenario -
// AprilTag full frame, with ROI tracking, OpenCV's ArUco, and AprilTag with the
// library's own contrast threshold - scored against the renderer's ground truth.
#include <array>
#include <string>

#include "hal/param_tree.hpp"
#include "runtime/bench/composition.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/tracking/apriltag_detector.hpp"

namespace imp::bench {

// Index 0: AprilTag full frame, 1: AprilTag with ROI tracking, 2: OpenCV ArUco,
// 3: the baseline - AprilTag full frame with libapriltag's own min_white_black_diff (5).
constexpr int kDetectMethods = 4;
struct DetectBenchResult {
  std::array<double, kDetectMethods> msPerFrame{}, detectionRate{}, cornerErrP95{};
  int images = 0, eligible = 0;
  std::uint64_t roiFullFrames = 0, roiFallbacks = 0;
};

// The figures on `frames` stereo frames of `config`'s simulated camera.
Result<DetectBenchResult> measureDetect(const ParamNode& config, int frames, const tracking::DetectorSettings& detector,
                                        const Composition& composition);
std::string detectBenchJson(const DetectBenchResult& r);
std::string detectBenchTable(const DetectBenchResult& r);

struct DetectBenchOptions {
  std::string config = config::kDefaultConfig;
  int frames = 150;
  bool json = false;
  tracking::DetectorSettings detector;
};
// The run config in fast pace, measured, the table (or JSON) printed on stdout.
Status runDetectBench(const DetectBenchOptions& options, const Composition& composition);

}  // namespace imp::bench
