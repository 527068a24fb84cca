#pragma once
// How the frame loop keeps its deadline: before a costly stage it asks whether the
// stage, at its recent cost, still fits in what is left of the frame's budget (with
// the later stages' cost reserved). When it does not, the stage runs degraded -
// detection in the tag regions only, then no detection at all (the last pose is
// reused), the hand of the last frame reused - instead of making the frame late.
// A stage's estimate is its worst recent run; a stage that was skipped has its
// estimate decay, so it is tried again a few frames later - except the full-frame
// search, whose cost is predicted from the partial searches' cost per pixel.
#include <array>
#include <cstdint>

namespace imp::pipeline {

// Vhmr: the device erased (masks, IBR, tool, shifted hand); its estimate is the whole
// picture's cost with it on, and without it the frame is plain video.
enum class CostlyStage : int { DetectFull = 0, DetectRoi, Track, Hand, Vhmr, Count };

struct DegradeCounts {
  std::uint64_t roiOnly = 0;     // frames whose detection was kept to the tag regions
  std::uint64_t poseReused = 0;  // frames with no detection: the last pose stood
  std::uint64_t handReused = 0;  // frames that showed and used the last frame's hand
  std::uint64_t vhmrOff = 0;     // tracked frames shown as plain video: VHMR would not have fitted
};

class DegradePolicy {
 public:
  // `budgetMs` for the CPU stages of one frame; disabled: everything always runs.
  // Until a partial search predicts it, the full-frame search is taken not to fit: a
  // first frame must not be late for a cost nobody has measured.
  DegradePolicy(double budgetMs, bool enabled) : budgetMs_(budgetMs), enabled_(enabled) {
    estimate_[static_cast<int>(CostlyStage::DetectFull)] = 2 * budgetMs;
  }

  void record(CostlyStage stage, double ms);
  // Whether `stage` fits after `elapsedMs` of the frame, reserving the estimates of `later`.
  bool fits(CostlyStage stage, double elapsedMs, std::initializer_list<CostlyStage> later = {}) const;
  // Called for a stage that did not run this frame.
  void skipped(CostlyStage stage);
  // A stage's cost known without running it (a full-frame search from a partial one's
  // cost per pixel): replaces the estimate, so it neither decays nor is retried blindly.
  void predict(CostlyStage stage, double ms) { estimate_[static_cast<int>(stage)] = ms; }
  double estimateMs(CostlyStage stage) const { return estimate_[static_cast<int>(stage)]; }
  double budgetMs() const { return budgetMs_; }

  DegradeCounts counts;

 private:
  double budgetMs_;
  bool enabled_;
  // Recent worst cost: jumps up to a slow run at once, falls back by 10 % per run.
  std::array<double, static_cast<int>(CostlyStage::Count)> estimate_{};
};

}  // namespace imp::pipeline
