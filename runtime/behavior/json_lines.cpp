#include "runtime/behavior/json_lines.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace imp::behavior {

namespace {

void appendString(std::string& out, std::string_view s) {
  out += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
      continue;
    }
    out += c;
  }
  out += '"';
}

class Parser {
 public:
  explicit Parser(std::string_view text) : s_(text) {}

  std::unexpected<Error> error(const std::string& what) const {
    return fail(ErrorCode::InvalidArgument, "JSON line, byte " + std::to_string(pos_) + ": " + what);
  }
  void ws() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r' || s_[pos_] == '\n')) ++pos_;
  }
  bool eat(char c) {
    ws();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool atEnd() {
    ws();
    return pos_ == s_.size();
  }
  char peek() {
    ws();
    return pos_ < s_.size() ? s_[pos_] : '\0';
  }

  Result<std::string> string() {
    if (!eat('"')) return error("expected a string");
    std::string out;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      char c = s_[pos_++];
      if (c == '\\') {
        if (pos_ >= s_.size()) break;
        const char e = s_[pos_++];
        switch (e) {
          case 'n': c = '\n'; break;
          case 't': c = '\t'; break;
          case 'r': c = '\r'; break;
          case 'b': c = '\b'; break;
          case 'f': c = '\f'; break;
          case '"': case '\\': case '/': c = e; break;
          default: return error("unsupported escape '\\" + std::string(1, e) + "'");
        }
      }
      out += c;
    }
    if (pos_ >= s_.size()) return error("unterminated string");
    ++pos_;
    return out;
  }

  // A scalar: number, true, false; null gives nullopt (the value is skipped).
  Result<std::optional<double>> scalar() {
    ws();
    for (const auto& [word, value] : {std::pair<std::string_view, double>{"true", 1.0}, {"false", 0.0}}) {
      if (s_.substr(pos_, word.size()) == word) {
        pos_ += word.size();
        return std::optional<double>(value);
      }
    }
    if (s_.substr(pos_, 4) == "null") {
      pos_ += 4;
      return std::optional<double>();
    }
    const std::string tail(s_.substr(pos_, 64));
    char* end = nullptr;
    const double v = std::strtod(tail.c_str(), &end);
    if (end == tail.c_str()) return error("expected a number");
    if (!std::isfinite(v)) return error("number out of range");
    pos_ += static_cast<std::size_t>(end - tail.c_str());
    return std::optional<double>(v);
  }

  // {"name": scalar, ...}
  Status flatObject(std::vector<std::pair<std::string, double>>& out) {
    if (!eat('{')) return error("expected an object");
    if (eat('}')) return {};
    do {
      auto name = string();
      if (!name) return std::unexpected(name.error());
      if (!eat(':')) return error("expected ':'");
      auto v = scalar();
      if (!v) return std::unexpected(v.error());
      if (*v) out.emplace_back(std::move(*name), **v);
    } while (eat(','));
    if (!eat('}')) return error("expected ',' or '}'");
    return {};
  }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string encodeJsonLine(std::string_view key, std::optional<std::uint64_t> seq,
                           const std::vector<std::string>& names, std::span<const double> values) {
  std::string out = "{";
  if (seq) out += "\"seq\":" + std::to_string(*seq) + ",";
  appendString(out, key);
  out += ":{";
  char buf[32];
  for (std::size_t k = 0; k < names.size() && k < values.size(); ++k) {
    if (k > 0) out += ',';
    appendString(out, names[k]);
    std::snprintf(buf, sizeof buf, ":%.17g", std::isfinite(values[k]) ? values[k] : 0.0);
    out += buf;
  }
  out += "}}\n";
  return out;
}

Result<JsonFrame> parseJsonLine(std::string_view line, std::string_view key) {
  if (line.size() > kMaxJsonLine) return fail(ErrorCode::InvalidArgument, "JSON line of " + std::to_string(line.size()) + " bytes is oversized");
  Parser p(line);
  JsonFrame frame;
  bool haveKey = false;
  if (!p.eat('{')) return p.error("expected an object");
  if (!p.eat('}')) {
    do {
      auto name = p.string();
      if (!name) return std::unexpected(name.error());
      if (!p.eat(':')) return p.error("expected ':'");
      if (*name == key) {
        if (auto s = p.flatObject(frame.values); !s) return std::unexpected(s.error());
        haveKey = true;
      } else if (p.peek() == '{') {
        std::vector<std::pair<std::string, double>> ignored;
        if (auto s = p.flatObject(ignored); !s) return std::unexpected(s.error());
      } else if (p.peek() == '"') {
        if (auto s = p.string(); !s) return std::unexpected(s.error());
      } else {
        auto v = p.scalar();
        if (!v) return std::unexpected(v.error());
        if (*name == "seq") frame.seq = *v;
      }
    } while (p.eat(','));
    if (!p.eat('}')) return p.error("expected ',' or '}'");
  }
  if (!p.atEnd()) return p.error("text after the object");
  if (!haveKey) return fail(ErrorCode::InvalidArgument, "JSON line has no \"" + std::string(key) + "\" object");
  return frame;
}

}  // namespace imp::behavior
