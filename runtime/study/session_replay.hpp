#pragma once
// A recorded study session as `imp replay` plays it back: its timeline's lines (a raw/
// folder beside it, or the replay has nothing to play), and the operator's commands at the
// moments the timeline has them, with the session's end - the schedule a SessionRunner
// gives again by the session's clock. Every member these read is type-checked where it is
// read: a line of the wrong shape is an error naming timeline.jsonl:LINE and the key.
#include <string>
#include <vector>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"
#include "runtime/study/session_runner.hpp"

namespace imp::study {

struct RecordedSession {
  std::string timelinePath;
  std::vector<json::Json> lines;
  std::vector<int> numbers;  // each line's number in the file
  json::Json start;          // its session_start line
  std::string participant, group, runConfig;  // of the session_start
};

// SESSION_DIR's timeline, which must have its session_start, and raw/index.csv.
Result<RecordedSession> readRecordedSession(const std::string& sessionDir);

Result<std::vector<ScheduledCommand>> operatorSchedule(const RecordedSession& session);

}  // namespace imp::study
