#pragma once
// One run of the frame loop for `imp bench faults`: a run config edited for the fault, the
// null display, no compositing, and what every frame showed (its camera time, the tracking
// mode) kept for the row to judge.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"
#include "runtime/behavior/behavior.hpp"
#include "runtime/faults/fault_parts.hpp"
#include "runtime/pipeline/run_stats.hpp"
#include "runtime/tracking/stereo_tracker.hpp"

namespace imp::faults {

// `root` with the value at `path` (maps made where missing) replaced by `yaml`.
Status setYaml(ParamNode& root, const std::vector<std::string>& path, const std::string& yaml);

struct FrameSeen {
  double timeS = 0;  // the camera's clock since the first frame
  tracking::TrackingMode mode = tracking::TrackingMode::Lost;
  bool held = false;  // lost, and the pose given is the last tracked one
};

struct LoopOutcome {
  std::string error;  // the run itself failed (prepare or loop); empty: it ran
  std::vector<FrameSeen> frames;
  pipeline::RunStats stats;
  bool hasBehavior = false;
  behavior::Health health;
  behavior::BehaviorStats behavior;
  std::optional<std::uint64_t> switchEdgesIgnored;  // the glove's debounce, as its backend counted it
  std::uint64_t eventsLost() const;  // user events the model side dropped (counted there)
};

struct LoopPlan {
  std::uint64_t frames = 200;  // about 6.7 s of the 30 Hz scenario
  std::string pace = "fast";
  std::string recordDir;  // record the camera frames there; empty: no recording
  // Called after each frame with what it showed; false ends the run early.
  std::function<bool(const FrameSeen&, const pipeline::RunStats&, behavior::Behavior*)> onFrame;
};

LoopOutcome runFaultLoop(const FaultParts& parts, ParamNode config, const LoopPlan& plan);

// The first frame at or after `fromS` whose tracking mode is not Lost; < 0 if none.
double firstTrackedAfter(const LoopOutcome& o, double fromS);

}  // namespace imp::faults
