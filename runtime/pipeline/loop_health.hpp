#pragma once
// What a running station says of its health in the daemon's status (issue 28: the console's
// health panel, `imp ctl status`): the frame loop's deadline misses and CPU p99 of this
// pipeline run, the behaviour model's and the haptic loop's state, the disk space left under
// the output folder.
#include <cstdint>
#include <string>

#include "runtime/core/json.hpp"
#include "runtime/pipeline/frame_loop.hpp"

namespace imp::pipeline {

struct LoopHealth {
  std::uint64_t frames = 0, deadlineMisses = 0, frameDeadlineMisses = 0;
  double cpuP99Ms = 0, budgetMs = 0;
  std::string model = "none", haptics = "none";
};

// On the loop's thread after a frame. The percentile and the model's health are read every
// 15th frame only: the status is read by people, not per frame.
void updateHealth(LoopHealth& h, const RunStats& stats, const LoopOptions& options);
// The status reply's members; the free space is read now.
json::Json healthJson(const LoopHealth& h, const std::string& outDir);

}  // namespace imp::pipeline
