#include "runtime/pipeline/loop_health.hpp"

#include <sys/statvfs.h>

#include "runtime/haptics/haptic_loop.hpp"

namespace imp::pipeline {

void updateHealth(LoopHealth& h, const RunStats& stats, const LoopOptions& options) {
  h.frames = stats.frames;
  h.deadlineMisses = stats.deadlineMisses;
  h.frameDeadlineMisses = stats.frameDeadlineMisses;
  h.budgetMs = stats.budgetMs;
  if (stats.frames % 15 != 1) return;
  h.cpuP99Ms = percentiles(stats.cpuFrameMs).p99;
  h.model = options.behavior ? behavior::toString(options.behavior->health().state) : "none";
  h.haptics = options.haptics ? (options.haptics->running() ? "running" : "stopped") : "none";
}

json::Json healthJson(const LoopHealth& h, const std::string& outDir) {
  json::Json j = {{"run_frames", h.frames},
                  {"deadline_misses", h.deadlineMisses},
                  {"frame_deadline_misses", h.frameDeadlineMisses},
                  {"cpu_frame_ms_p99", json::fixed(h.cpuP99Ms, 3)},
                  {"budget_ms", json::fixed(h.budgetMs, 2)},
                  {"model", h.model},
                  {"haptics", h.haptics}};
  struct statvfs fs {};
  j["disk_free_mb"] = statvfs(outDir.c_str(), &fs) == 0
                          ? json::fixed(static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize) / 1e6, 1)
                          : json::Json(nullptr);
  return j;
}

}  // namespace imp::pipeline
