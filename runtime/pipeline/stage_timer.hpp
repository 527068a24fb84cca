#pragma once
// The frame loop's stopwatch: every stage's time on the monotonic clock into its
// RunStats series (reserved up front: no growth per frame), and the sum of the CPU
// stages of the current frame, which the degrade policy weighs against the budget.
#include <array>
#include <vector>

#include "hal/clock.hpp"
#include "runtime/pipeline/run_stats.hpp"

namespace imp::pipeline {

inline double msSince(TimestampNs t0) { return nsToSeconds(monotonicNowNs() - t0) * 1e3; }

class StageTimer {
 public:
  enum Stage { Acquire, Input, Detect, Track, Hand, State, Overlay, Render, Record, Present, kStageCount };

  // The series live in `stats.stageMs` under the stages' names.
  void bind(RunStats& stats, std::size_t reserve) {
    static constexpr const char* kNames[kStageCount] = {"acquire", "input", "detect", "track",  "hand",
                                                        "state",   "overlay", "render", "record", "present"};
    for (int s = 0; s < kStageCount; ++s) {
      series_[s] = &stats.stageMs[kNames[s]];
      series_[s]->reserve(reserve);
    }
  }

  void startFrame() { cpuMs_ = 0; }
  // Runs a CPU stage, timed; its time counts towards the frame's CPU budget.
  template <class Body>
  void cpu(Stage stage, Body&& body) {
    const TimestampNs t0 = monotonicNowNs();
    body();
    const double ms = msSince(t0);
    series_[stage]->push_back(ms);
    cpuMs_ += ms;
  }
  void add(Stage stage, double ms) { series_[stage]->push_back(ms); }
  double cpuMs() const { return cpuMs_; }
  double last(Stage stage) const { return series_[stage]->back(); }

 private:
  std::array<SampleSeries*, kStageCount> series_{};
  double cpuMs_ = 0;
};

}  // namespace imp::pipeline
