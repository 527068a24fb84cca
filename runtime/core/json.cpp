#include "runtime/core/json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <set>
#include <vector>

namespace imp::json {
namespace {

// nlohmann's what() starts "[json.exception.parse_error.101] parse error at line 1,
// column 3: "; the offset is reported on its own, so only the reason is kept.
std::string reasonOf(const nlohmann::json::exception& e) {
  std::string_view text = e.what();
  if (const auto bracket = text.find("] "); bracket != std::string_view::npos) text.remove_prefix(bracket + 2);
  if (text.starts_with("parse error")) {
    if (const auto colon = text.find(": "); colon != std::string_view::npos) text.remove_prefix(colon + 2);
  }
  return std::string(text);
}

// Doubles above 2^53 are whole anyway; below it a whole value is written as an integer.
Json wholeOrDouble(double x) {
  if (!std::isfinite(x)) return nullptr;
  if (x == std::trunc(x) && std::fabs(x) < 9007199254740992.0) return static_cast<std::int64_t>(x);
  return x;
}

std::string scalarText(const Json& value) {
  return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

bool expands(const Json& object, Layout layout, int depth) {
  if (layout != Layout::Block || object.empty()) return false;
  return depth == 0 || std::all_of(object.begin(), object.end(), [](const Json& member) { return member.is_object(); });
}

void write(const Json& value, Layout layout, int depth, std::string& out) {
  const char* comma = layout == Layout::Wire ? "," : ", ";
  if (value.is_array()) {
    out += '[';
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (it != value.begin()) out += comma;
      write(*it, layout, depth + 1, out);
    }
    out += ']';
    return;
  }
  if (!value.is_object()) {
    out += scalarText(value);
    return;
  }
  const bool expanded = expands(value, layout, depth);
  const std::string indent(expanded ? 2 * static_cast<std::size_t>(depth + 1) : 0, ' ');
  out += '{';
  for (auto it = value.begin(); it != value.end(); ++it) {
    if (it != value.begin()) out += expanded ? "," : comma;
    if (expanded) out.append("\n").append(indent);
    out += scalarText(Json(it.key()));
    out += layout == Layout::Wire ? ":" : ": ";
    write(it.value(), layout, depth + 1, out);
  }
  if (expanded) out.append("\n").append(indent.size() - 2, ' ');
  out += '}';
}

// Deeper than this no file or request of ours goes: a text nested further (a line of a
// million '[') is refused, not built - the parser's stack and every recursive reader of
// the value stay bounded.
constexpr int kMaxJsonDepth = 100;

// The keys seen so far in each object still open, innermost last: a key met twice in one
// object is remembered (the first such), for parseJson to refuse the text. Values nested
// past kMaxJsonDepth are dropped as they are read and the text refused after.
class DuplicateKeys {
 public:
  bool operator()(int depth, Json::parse_event_t event, Json& parsed) {
    using Event = Json::parse_event_t;
    if (depth > kMaxJsonDepth) {
      tooDeep_ = true;
      return false;
    }
    if (event == Event::object_start) open_.emplace_back();
    if (event == Event::object_end && !open_.empty()) open_.pop_back();
    if (event == Event::key && !open_.empty() && !open_.back().insert(parsed.get<std::string>()).second &&
        !first_)
      first_ = parsed.get<std::string>();
    return true;
  }
  const std::optional<std::string>& first() const { return first_; }
  bool tooDeep() const { return tooDeep_; }

 private:
  bool tooDeep_ = false;
  std::vector<std::set<std::string>> open_;
  std::optional<std::string> first_;
};

std::string shortened(std::string text) {
  if (text.size() > 64) text = text.substr(0, 64) + "...";
  return text;
}

}  // namespace

Result<Json> parseJson(std::string_view text, std::string_view what) {
  // nlohmann's lexer takes a NUL byte for the end of the input and ignores what follows:
  // {"cmd":"mark"}\0{"cmd":"stop-session"} was read as the mark alone (issue 30). A NUL is
  // never valid JSON text (inside a string it would be an unescaped control character).
  if (const auto nul = text.find('\0'); nul != std::string_view::npos)
    return fail(ErrorCode::InvalidArgument, std::string(what) + ": byte " + std::to_string(nul) + ": a NUL byte");
  try {
    // Duplicate keys are refused, not resolved (nlohmann keeps the last): on the control
    // socket {"cmd":"status","cmd":"shutdown"} read as status by a reader that keeps the
    // first would shut the daemon down (issue 30).
    DuplicateKeys duplicates;
    Json value = Json::parse(text.data(), text.data() + text.size(), std::ref(duplicates));
    if (duplicates.tooDeep())
      return fail(ErrorCode::InvalidArgument,
                  std::string(what) + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    if (duplicates.first())
      return fail(ErrorCode::InvalidArgument,
                  std::string(what) + ": duplicate key \"" + shortened(*duplicates.first()) + "\" (each key once)");
    return value;
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;  // nlohmann counts the first byte as 1
    return fail(ErrorCode::InvalidArgument,
                std::string(what) + ": byte " + std::to_string(offset) + ": " + reasonOf(e));
  } catch (const nlohmann::json::exception& e) {  // a number out of range: no offset given
    return fail(ErrorCode::InvalidArgument, std::string(what) + ": " + reasonOf(e));
  }
}

std::optional<std::string> getString(const Json& object, std::string_view key) {
  if (!object.is_object()) return std::nullopt;
  const auto it = object.find(std::string(key));
  if (it == object.end() || !it->is_string()) return std::nullopt;
  return it->get<std::string>();
}

std::string kindOf(const Json& value) {
  if (value.is_object()) return "an object";
  if (value.is_array()) return "an array";
  if (value.is_string()) return "a string";
  if (value.is_number()) return "a number";
  if (value.is_boolean()) return "true or false";
  return "null";
}

Json number(double x) { return wholeOrDouble(x); }

Json significant(double x, int digits) {
  if (!std::isfinite(x)) return nullptr;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", std::clamp(digits, 1, 17), x);
  return wholeOrDouble(std::strtod(buf, nullptr));
}

Json fixed(double x, int places) {
  // Past 1e15 no digit after the point survives in a double: nothing to round.
  if (!std::isfinite(x) || std::fabs(x) >= 1e15) return wholeOrDouble(x);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(places, 0, 17), x);
  return wholeOrDouble(std::strtod(buf, nullptr));
}

std::string formatJson(const Json& value, Layout layout) {
  std::string out;
  write(value, layout, 0, out);
  return out;
}

}  // namespace imp::json
