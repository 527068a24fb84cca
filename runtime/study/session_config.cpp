#include "runtime/study/session_config.hpp"

#include "runtime/core/behavior_config.hpp"
#include "runtime/core/config_files.hpp"

namespace imp::study {
namespace {

Result<ScheduledCommand> readCommand(const ParamNode& node) {
  if (!node.isMap()) return node.error("an operator command is a map {at: S, cmd: ...}");
  if (auto s = node.checkKeys({"at", "cmd", "note", "questionnaire", "item", "value"}); !s) return std::unexpected(s.error());
  auto at = node.get<double>("at");
  auto cmd = node.get<std::string>("cmd");
  if (!at) return std::unexpected(at.error());
  if (!cmd) return std::unexpected(cmd.error());
  if (!(*at >= 0)) return node.at("at").value()->error("must be >= 0 (session seconds)");
  ScheduledCommand c;
  c.atS = *at;
  if (*cmd == "stop-session") {
    c.stopSession = true;
    return c;
  }
  if (*cmd != "next-task" && *cmd != "abort-task" && *cmd != "mark" && *cmd != "answer")
    return node.at("cmd").value()->error("expected next-task, abort-task, mark, answer or stop-session, got '" + *cmd + "'");
  c.command.cmd = *cmd;
  auto note = node.getOr<std::string>("note", "");
  if (!note) return std::unexpected(note.error());
  c.command.note = *note;
  if (*cmd == "answer") {
    auto q = node.get<std::string>("questionnaire");
    auto item = node.get<std::string>("item");
    auto value = node.get<double>("value");
    if (!q) return std::unexpected(q.error());
    if (!item) return std::unexpected(item.error());
    if (!value) return std::unexpected(value.error());
    c.command.questionnaire = *q, c.command.item = *item, c.command.value = *value;
  }
  return c;
}

}  // namespace

std::string modelOf(const ParamNode& runConfig) {
  auto section = runConfig.atPath({"prototype", "behavior"});
  if (!section) return "none";
  auto b = behavior::parseBehaviorConfig(**section);
  if (!b) return "none";
  if (b->kind == "fmu") return "fmu " + b->fmuPath;
  return b->kind + " " + b->tcp.bind + ":" + std::to_string(b->tcp.port);
}

bool validParticipantId(const std::string& id) {
  if (id.empty() || id.size() > 64 || id.front() == '.') return false;
  for (char c : id) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '/' || c == '\\' || u < 0x20 || u == 0x7f) return false;
  }
  return true;
}

Result<std::optional<SessionConfig>> readSessionConfig(const ParamNode& runConfig) {
  const ParamNode* s = runConfig.find("session");
  if (s == nullptr) return std::optional<SessionConfig>{};
  if (auto k = s->checkKeys({"study", "participant", "group", "dir", "video", "raw", "operator"}); !k)
    return std::unexpected(k.error());
  SessionConfig c;
  c.where = s->where();
  auto study = s->get<std::string>("study");
  auto participant = s->get<std::string>("participant");
  auto group = s->get<std::string>("group");
  auto dir = s->getOr<std::string>("dir", "");
  auto video = s->getOr<bool>("video", true);
  auto raw = s->getOr<bool>("raw", false);
  for (auto* r : {&study, &participant, &group, &dir})
    if (!*r) return std::unexpected(r->error());
  if (!video) return std::unexpected(video.error());
  if (!raw) return std::unexpected(raw.error());
  if (!validParticipantId(*participant))
    return s->at("participant").value()->error("1 to 64 bytes, no '/', no control characters, not starting with '.' (it names a folder)");
  c.studyFile = config::resolveRelative(s->at("study").value()->file(), *study);
  c.participant = *participant, c.group = *group, c.studyDir = *dir, c.video = *video, c.raw = *raw;
  if (const ParamNode* ops = s->find("operator")) {
    if (!ops->isList()) return ops->error("a list of {at, cmd, ...}");
    for (const ParamNode& item : ops->items()) {
      auto cmd = readCommand(item);
      if (!cmd) return std::unexpected(cmd.error());
      if (!c.schedule.empty() && cmd->atS < c.schedule.back().atS) return item.error("the operator's commands go in time order");
      c.schedule.push_back(*cmd);
    }
  }
  return std::optional<SessionConfig>(std::move(c));
}

}  // namespace imp::study
