#include "runtime/core/json_object.hpp"

#include <cctype>
#include <charconv>
#include <cstdio>

namespace imp::json {
namespace {

struct Parser {
  std::string_view s;
  std::size_t i = 0;

  std::unexpected<Error> error(const std::string& what) const {
    return fail(ErrorCode::InvalidArgument, "JSON at byte " + std::to_string(i) + ": " + what);
  }
  void skipSpace() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  }
  bool eat(char c) {
    skipSpace();
    if (i < s.size() && s[i] == c) return ++i, true;
    return false;
  }
  Result<std::string> string() {
    if (!eat('"')) return error("expected a string");
    std::string out;
    while (i < s.size() && s[i] != '"') {
      char c = s[i++];
      if (static_cast<unsigned char>(c) < 0x20) return error("control character in a string");
      if (c == '\\') {
        if (i >= s.size()) break;
        const char e = s[i++];
        switch (e) {
          case 'n': c = '\n'; break;
          case 't': c = '\t'; break;
          case 'r': c = '\r'; break;
          case 'b': c = '\b'; break;
          case 'f': c = '\f'; break;
          case '"': case '\\': case '/': c = e; break;
          default: return error(std::string("unsupported escape \\") + e);
        }
      }
      out += c;
    }
    if (i >= s.size()) return error("unterminated string");
    ++i;
    return out;
  }
  Result<Value> value() {
    skipSpace();
    Value v;
    if (i >= s.size()) return error("expected a value");
    if (s[i] == '"') {
      auto str = string();
      if (!str) return std::unexpected(str.error());
      v.kind = Value::Kind::String;
      v.text = *str;
      return v;
    }
    for (auto [word, kind, b] : {std::tuple{"true", Value::Kind::Bool, true}, {"false", Value::Kind::Bool, false},
                                 {"null", Value::Kind::Null, false}}) {
      const std::string_view w(word);
      if (s.substr(i, w.size()) == w) {
        i += w.size();
        v.kind = kind;
        v.boolean = b;
        return v;
      }
    }
    double d = 0;
    auto [end, ec] = std::from_chars(s.data() + i, s.data() + s.size(), d);
    if (ec != std::errc()) return error("expected a string, number, true, false or null");
    i = static_cast<std::size_t>(end - s.data());
    v.kind = Value::Kind::Number;
    v.number = d;
    return v;
  }
};

}  // namespace

Result<Object> parseObject(std::string_view text) {
  Parser p{text};
  if (!p.eat('{')) return p.error("expected '{'");
  Object out;
  if (!p.eat('}')) {
    do {
      p.skipSpace();
      auto key = p.string();
      if (!key) return std::unexpected(key.error());
      if (!p.eat(':')) return p.error("expected ':'");
      auto v = p.value();
      if (!v) return std::unexpected(v.error());
      out[*key] = *v;
    } while (p.eat(','));
    if (!p.eat('}')) return p.error("expected ',' or '}' (nested values are not supported)");
  }
  p.skipSpace();
  if (p.i != text.size()) return p.error("text after the object");
  return out;
}

std::optional<std::string> getString(const Object& o, std::string_view key) {
  auto it = o.find(key);
  if (it == o.end() || it->second.kind != Value::Kind::String) return std::nullopt;
  return it->second.text;
}

std::string quote(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace imp::json
