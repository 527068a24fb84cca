#include "runtime/tracking/frame_tracker.hpp"

namespace imp::tracking {

const PoseOutput& FrameTracker::process(const StereoFrame& f) {
  DetectInput in{f, true, frames_++, {nullptr, nullptr}};
  if (last_) in.expected[0] = last_->expected[0], in.expected[1] = last_->expected[1];
  const DetectOutput d = detect_.process(in);
  return last_.emplace(pose_.process({{d.tags[0], d.tags[1]}, f.timestampLeft}));
}

}  // namespace imp::tracking
