#include "runtime/pipeline/degrade_policy.hpp"

#include <algorithm>

namespace imp::pipeline {

void DegradePolicy::record(CostlyStage stage, double ms) {
  double& e = estimate_[static_cast<int>(stage)];
  e = std::max(ms, 0.9 * e + 0.1 * ms);
}

bool DegradePolicy::fits(CostlyStage stage, double elapsedMs, std::initializer_list<CostlyStage> later) const {
  if (!enabled_) return true;
  double need = elapsedMs + estimateMs(stage);
  for (CostlyStage s : later) need += estimateMs(s);
  return need <= budgetMs_;
}

// 5 % a frame: a stage twice over budget is retried about every 14 frames.
void DegradePolicy::skipped(CostlyStage stage) { estimate_[static_cast<int>(stage)] *= 0.95; }

}  // namespace imp::pipeline
