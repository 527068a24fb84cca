#include "runtime/study/session_replay.hpp"

#include <array>
#include <filesystem>

#include "runtime/study/timeline_compare.hpp"
#include "runtime/study/timeline_fields.hpp"

namespace imp::study {
namespace {

// An operator line's command with every argument it may carry, each of its type.
Status readCommand(const json::Json& l, const std::string& where, OperatorCommand& c) {
  auto cmd = stringAt(l, "cmd", where);
  if (!cmd) return std::unexpected(cmd.error());
  c.cmd = *cmd;
  for (auto [key, field] : {std::pair{"note", &c.note}, {"questionnaire", &c.questionnaire}, {"item", &c.item},
                            {"type", &c.type}}) {
    auto text = optionalStringAt(l, key, where);
    if (!text) return std::unexpected(text.error());
    *field = std::move(*text);
  }
  auto value = optionalSignedAt(l, "value", where);
  if (!value) return std::unexpected(value.error());
  c.value = *value;
  auto mark = optionalCountAt(l, "mark", where);
  if (!mark) return std::unexpected(mark.error());
  c.mark = *mark;
  return {};
}

// The members the replay and its comparison read of every line, each of its type; the
// session_start's names into `r`.
Status checkLine(const json::Json& l, const std::string& where, RecordedSession& r) {
  if (!l.is_object()) return fail(ErrorCode::InvalidArgument, where + "a timeline line is an object, not " + json::kindOf(l));
  auto kind = stringAt(l, "kind", where);
  if (!kind) return std::unexpected(kind.error());
  if (const auto seq = l.find("seq"); seq != l.end() && !seq->is_number_unsigned())
    return keyError(l, "seq", "a whole number >= 1", where);
  if (l.contains("t"))
    if (auto t = numberAt(l, "t", where); !t) return std::unexpected(t.error());
  if (*kind == "task_end")
    if (auto time = numberAt(l, "time_s", where); !time) return std::unexpected(time.error());
  if (*kind != "session_start") return {};
  auto names = std::array{stringAt(l, "participant", where), stringAt(l, "group", where), stringAt(l, "run_config", where)};
  for (const auto& n : names)
    if (!n) return std::unexpected(n.error());
  r.start = l;
  r.participant = *names[0], r.group = *names[1], r.runConfig = *names[2];
  return {};
}

}  // namespace

Result<std::vector<ScheduledCommand>> operatorSchedule(const RecordedSession& session) {
  std::vector<ScheduledCommand> schedule;
  for (std::size_t i = 0; i < session.lines.size(); ++i) {
    const json::Json& l = session.lines[i];
    const std::string where = session.timelinePath + ":" + std::to_string(session.numbers[i]) + ": ";
    const std::string kind = json::getString(l, "kind").value_or("");
    if (kind != "session_end" && kind != "operator") continue;
    ScheduledCommand c;
    auto t = numberAt(l, "t", where);
    if (!t) return std::unexpected(t.error());
    c.atS = *t;
    c.stopSession = kind == "session_end";
    if (!c.stopSession)
      if (auto s = readCommand(l, where, c.command); !s) return std::unexpected(s.error());
    schedule.push_back(std::move(c));
  }
  return schedule;
}

Result<RecordedSession> readRecordedSession(const std::string& session) {
  RecordedSession r;
  r.timelinePath = session + "/timeline.jsonl";
  auto t = readTimelineLines(r.timelinePath);
  if (!t) return std::unexpected(t.error());
  r.lines = std::move(t->lines);
  r.numbers = std::move(t->numbers);
  for (std::size_t i = 0; i < r.lines.size(); ++i)
    if (auto s = checkLine(r.lines[i], r.timelinePath + ":" + std::to_string(r.numbers[i]) + ": ", r); !s)
      return std::unexpected(s.error());
  if (r.start.is_null()) return fail(ErrorCode::InvalidArgument, r.timelinePath + ": no session_start line");
  if (!std::filesystem::exists(session + "/raw/index.csv"))
    return fail(ErrorCode::NotFound, session + "/raw: the session was recorded without its raw frames (session.raw: true)");
  return r;
}

}  // namespace imp::study
