#pragma once
// Flat JSON objects for line protocols (the daemon's control socket): string,
// number, true/false/null values, one level deep. Parse errors give the byte offset.
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "hal/result.hpp"

namespace imp::json {

struct Value {
  enum class Kind { Null, Bool, Number, String } kind = Kind::Null;
  bool boolean = false;
  double number = 0;
  std::string text;
};

using Object = std::map<std::string, Value, std::less<>>;

Result<Object> parseObject(std::string_view text);
std::optional<std::string> getString(const Object& o, std::string_view key);

// Text as a JSON string literal, quotes included.
std::string quote(std::string_view text);

}  // namespace imp::json
