#pragma once
// AprilTag 3 detection (libapriltag) over a grey image view. Corners come in
// AprilTag's fixed order (see hal/ground_truth.hpp), which solves correspondence.
#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "hal/image.hpp"
#include "hal/result.hpp"

namespace imp::tracking {

struct DetectorSettings {
  std::string family = "tag36h11";
  float decimate = 2.0f;  // quad_decimate: >1 is faster; edges are refined back at full resolution
  int threads = 1;
  double sharpening = 0.25;
  float blurSigma = 0.0f;
  bool refineEdges = true;
  // Grey levels: image tiles whose local contrast is below this are not thresholded.
  // libapriltag's default of 5 lets sensor noise (sigma ~2 grey levels) through as
  // thousands of spurious components - 7x the time on the sim frames, same tags found.
  int minWhiteBlackDiff = 20;
};

struct TagDetection {
  int id = 0;
  std::array<Eigen::Vector2d, 4> cornersPx;  // pixel centres at integer coordinates
  int hamming = 0;
  float decisionMargin = 0;
};

class AprilTagDetector {
 public:
  static Result<std::unique_ptr<AprilTagDetector>> create(const DetectorSettings& settings);
  ~AprilTagDetector();
  AprilTagDetector(const AprilTagDetector&) = delete;
  AprilTagDetector& operator=(const AprilTagDetector&) = delete;

  // `gray` must be Gray8. The returned vector is reused between calls.
  Result<const std::vector<TagDetection>*> detect(const ImageView& gray);

 private:
  struct Impl;
  explicit AprilTagDetector(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace imp::tracking
