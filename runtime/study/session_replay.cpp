#include "runtime/study/session_replay.hpp"

#include <filesystem>

#include "runtime/study/timeline_compare.hpp"

namespace imp::study {

std::vector<ScheduledCommand> operatorSchedule(const std::vector<json::Json>& lines) {
  std::vector<ScheduledCommand> schedule;
  for (const json::Json& l : lines) {
    const std::string kind = l.value("kind", "");
    ScheduledCommand c;
    c.atS = l.value("t", 0.0);
    if (kind == "session_end") {
      c.stopSession = true;
      schedule.push_back(c);
    }
    if (kind != "operator") continue;
    c.command.cmd = l.value("cmd", "");
    c.command.note = l.value("note", "");
    c.command.questionnaire = l.value("questionnaire", "");
    c.command.item = l.value("item", "");
    c.command.value = l.value("value", 0.0);
    schedule.push_back(c);
  }
  return schedule;
}

Result<RecordedSession> readRecordedSession(const std::string& session) {
  auto t = readTimelineLines(session + "/timeline.jsonl");
  if (!t) return std::unexpected(t.error());
  RecordedSession r{std::move(t->lines), nullptr};
  for (const json::Json& l : r.lines)
    if (l.value("kind", "") == "session_start") r.start = l;
  if (r.start.is_null()) return fail(ErrorCode::InvalidArgument, session + "/timeline.jsonl: no session_start line");
  if (!std::filesystem::exists(session + "/raw/index.csv"))
    return fail(ErrorCode::NotFound, session + "/raw: the session was recorded without its raw frames (session.raw: true)");
  return r;
}

}  // namespace imp::study
