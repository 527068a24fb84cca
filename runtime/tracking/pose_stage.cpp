#include "runtime/tracking/pose_stage.hpp"

namespace imp::tracking {

PoseOutput PoseStage::process(const PoseInput& in) {
  static const std::vector<TagDetection> none;
  const TrackingResult& r = tracker_.track(in.tags[0] ? *in.tags[0] : none, in.tags[1] ? *in.tags[1] : none);
  if (!r.lost) shown_ = filter_.filter(r.T_camL_board, in.timestamp);
  for (int e = 0; e < 2; ++e) tracker_.predictTags(e, expected_[e]);
  return PoseOutput{&r, shown_, {&expected_[0], &expected_[1]}};
}

}  // namespace imp::tracking
