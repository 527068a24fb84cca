#pragma once
// A recorded study session as `imp replay` plays it back: its timeline's lines (a raw/
// folder beside it, or the replay has nothing to play), and the operator's commands at the
// moments the timeline has them, with the session's end - the schedule a SessionRunner
// gives again by the session's clock.
#include <string>
#include <vector>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"
#include "runtime/study/session_runner.hpp"

namespace imp::study {

struct RecordedSession {
  std::vector<json::Json> lines;
  json::Json start;  // its session_start line
};

// SESSION_DIR's timeline, which must have its session_start, and raw/index.csv.
Result<RecordedSession> readRecordedSession(const std::string& sessionDir);

std::vector<ScheduledCommand> operatorSchedule(const std::vector<json::Json>& lines);

}  // namespace imp::study
