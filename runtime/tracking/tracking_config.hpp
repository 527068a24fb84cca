#pragma once
// The run config's `tracking:` section: detector (family, decimate, threads,
// sharpening, blur, refine_edges, min_white_black_diff), ROI tracking, LM (huber_px, max_iterations)
// and the optional pose filter. Every key is optional; unknown keys are errors.
#include "hal/param_tree.hpp"
#include "runtime/tracking/apriltag_detector.hpp"
#include "runtime/tracking/pose_filter.hpp"
#include "runtime/tracking/roi_tag_detector.hpp"
#include "runtime/tracking/stereo_tracker.hpp"

namespace imp::tracking {

struct TrackingConfig {
  DetectorSettings detector;
  RoiSettings roi;
  TrackerSettings tracker;
  PoseFilterSettings filter;
};

Result<TrackingConfig> parseTrackingConfig(const ParamNode& node);

}  // namespace imp::tracking
