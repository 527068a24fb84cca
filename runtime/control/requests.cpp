#include "runtime/control/requests.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace imp::control {
namespace {

using K = RequestField::Kind;

constexpr std::array kLoadPrototype{RequestField{K::Text, "path", "path", true, "prototype YAML (inside daemon.allowed_roots)"}};
constexpr std::array kStartSession{
    RequestField{K::Text, "name", "participant", true, "participant id (a folder name)"},
    RequestField{K::Text, "study", "study", false, "study file (default: the config's session.study)"},
    RequestField{K::Text, "group", "group", false, "the participant's group (needed with a study)"},
    RequestField{K::Text, "dir", "dir", false, "where the study's sessions go, under --out"},
    RequestField{K::Flag, "raw", "raw", false, "also record raw/ (frames and input events) for imp replay"}};
constexpr std::array kMark{RequestField{K::Text, "type", "type", false, "a marker type of the study file (markers:)"},
                           RequestField{K::Text, "note", "note", false, "what the observer saw"}};
constexpr std::array kEditMark{RequestField{K::Integer, "mark", "mark", true, "the mark's number (the reply to mark)"},
                               RequestField{K::Text, "note", "note", true, "the corrected note"}};
constexpr std::array kAnswer{RequestField{K::Text, "questionnaire", "questionnaire", true, "questionnaire id"},
                             RequestField{K::Text, "item", "item", true, "item id"},
                             RequestField{K::Number, "value", "value", true, "on the questionnaire's scale"}};
constexpr std::array kNote{RequestField{K::Text, "note", "note", false, "a note for the timeline"}};

const std::array kRequests{
    RequestKind{"status", "the daemon's state, fps, tracking mode and session", {}, false},
    RequestKind{"start-session", "start a participant's session", kStartSession},
    RequestKind{"next-task", "start the study's next task", kNote},
    RequestKind{"abort-task", "end the running task as aborted", kNote},
    RequestKind{"mark", "put a mark on the session's timeline", kMark, false},
    RequestKind{"edit-mark", "correct a mark's note (a correction line; the mark stays)", kEditMark, false},
    RequestKind{"answer", "a questionnaire answer", kAnswer},
    RequestKind{"stop-session", "end the session (a running task ends as aborted)", {}},
    RequestKind{"load-prototype", "check a prototype file and reload on it", kLoadPrototype},
    RequestKind{"reload", "reload the config (between sessions)", {}},
    RequestKind{"shutdown", "stop the daemon", {}},
};

Result<json::Json> parseValue(const RequestField& f, std::string_view cmd, std::string_view text) {
  const std::string where = std::string(cmd) + ": \"" + std::string(f.name) + "\": ";
  if (f.kind == K::Text) return json::Json(std::string(text));
  if (f.kind == K::Flag) {
    if (text != "true" && text != "false")
      return fail(ErrorCode::InvalidArgument, where + "expected true or false, not '" + std::string(text) + "'");
    return json::Json(text == "true");
  }
  if (f.kind == K::Integer) {
    long long v = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || v < 0)
      return fail(ErrorCode::InvalidArgument, where + "expected a whole number >= 0, not '" + std::string(text) + "'");
    return json::Json(v);
  }
  double v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    return fail(ErrorCode::InvalidArgument, where + "expected a number, not '" + std::string(text) + "'");
  return json::Json(v);
}

Status checkKind(const RequestField& f, std::string_view cmd, const json::Json& v) {
  const bool ok = f.kind == K::Text      ? v.is_string()
                  : f.kind == K::Flag    ? v.is_boolean()
                  : f.kind == K::Integer ? v.is_number_integer() && v.get<long long>() >= 0
                                         : v.is_number() && std::isfinite(v.get<double>());
  if (ok) return {};
  const char* expected = f.kind == K::Text      ? "a string"
                         : f.kind == K::Flag    ? "true or false"
                         : f.kind == K::Integer ? "a whole number >= 0"
                                                : "a number";
  return fail(ErrorCode::InvalidArgument,
              std::string(cmd) + ": \"" + std::string(f.name) + "\": expected " + expected + ", not " + json::kindOf(v));
}

}  // namespace

std::span<const RequestKind> requests() { return kRequests; }

const RequestKind* findRequest(std::string_view cmd) {
  for (const RequestKind& r : kRequests)
    if (r.cmd == cmd) return &r;
  return nullptr;
}

Result<json::Json> buildRequest(std::string_view cmd, const std::map<std::string, std::string, std::less<>>& values) {
  const RequestKind* kind = findRequest(cmd);
  if (!kind) return fail(ErrorCode::InvalidArgument, "unknown request '" + std::string(cmd) + "'");
  json::Json request = {{"cmd", std::string(cmd)}};
  for (const RequestField& f : kind->fields) {
    auto it = values.find(f.name);
    if (it == values.end()) {
      if (f.required) return fail(ErrorCode::InvalidArgument, std::string(cmd) + " needs --" + std::string(f.option));
      continue;
    }
    auto v = parseValue(f, cmd, it->second);
    if (!v) return std::unexpected(v.error());
    request[std::string(f.name)] = std::move(*v);
  }
  return request;
}

Status checkRequest(const json::Json& request) {
  if (!request.is_object()) return fail(ErrorCode::InvalidArgument, "a request is a JSON object, not " + json::kindOf(request));
  const auto cmd = json::getString(request, "cmd");
  if (!cmd) return fail(ErrorCode::InvalidArgument, "\"cmd\": a string naming the request is needed");
  const RequestKind* kind = findRequest(*cmd);
  if (!kind) return fail(ErrorCode::InvalidArgument, "\"cmd\": unknown request '" + *cmd + "'");
  for (const auto& [name, value] : request.items()) {
    if (name == "cmd") continue;
    const RequestField* field = nullptr;
    for (const RequestField& f : kind->fields)
      if (f.name == name) field = &f;
    if (!field) return fail(ErrorCode::InvalidArgument, *cmd + ": \"" + name + "\": not a field of this request");
    if (auto s = checkKind(*field, *cmd, value); !s) return s;
  }
  for (const RequestField& f : kind->fields)
    if (f.required && !request.contains(f.name))
      return fail(ErrorCode::InvalidArgument, *cmd + ": \"" + std::string(f.name) + "\": missing");
  return {};
}

}  // namespace imp::control
