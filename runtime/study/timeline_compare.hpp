#pragma once
// Whether a replayed session reproduced its timeline (`imp replay`): the same user events
// in the same order; the same tasks started and ended with the same outcomes and error
// counts, the same errors and answers, in the same order - and how far apart the task
// times are. Model state lines are not compared one by one, nor how the two streams
// interleave: the model steps on its own clock, so a change may land a frame earlier or
// later; what it decides (a task's end, its time) is compared.
#include <string>
#include <vector>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"
#include "runtime/study/session_results.hpp"  // readTimelineLines

namespace imp::study {

struct TimelineComparison {
  bool same = false;              // the compared sequences are equal
  std::size_t compared = 0;       // lines compared (of the original)
  std::string firstDifference;    // "line 12: task_end t2 success 1 vs task_end t2 timeout 1"
  double maxTaskTimeDiffS = 0;    // largest |time_s| difference of a task both ended
  std::vector<double> originalTimes, replayTimes;  // time_s per ended task, in order
};

TimelineComparison compareTimelines(const std::vector<json::Json>& original, const std::vector<json::Json>& replay);

}  // namespace imp::study
