#pragma once
// JSON through nlohmann-json: the one parse every reader uses (errors name the byte
// offset), numbers rounded the way people read them, and the layouts every writer
// shares. Objects keep their members in insertion order (ordered_json), so a file reads
// in the order it was written and a JSON line's values stay in line order.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>

#include "hal/result.hpp"

namespace imp::json {

using Json = nlohmann::ordered_json;

// `text` as one JSON value. Errors read "<what>: byte N: <why>", N being the 0-based
// offset of the byte where the parser found the text wrong (its length when it ended early).
Result<Json> parseJson(std::string_view text, std::string_view what);

// The string member `key` of an object, or nullopt when missing or not a string.
std::optional<std::string> getString(const Json& object, std::string_view key);

// "an object", "an array", "a string", "a number", "true or false", "null": for errors
// that say what a value is instead of what was expected.
std::string kindOf(const Json& value);

// Numbers for output. nlohmann prints the shortest text that reads back as the same
// double, so a value rounded here prints as rounded ("%.4g" -> significant(x, 4), "%.3f"
// -> fixed(x, 3)). Whole values print without ".0"; NaN and infinity, which JSON has
// no text for, become null.
Json number(double x);
Json significant(double x, int digits);
Json fixed(double x, int places);

enum class Layout {
  Wire,   // {"a":1,"b":[1,2]}: no spaces (the JSON-lines link)
  Line,   // {"a": 1, "b": [1, 2]}: one line, spaced (control replies, console output)
  Block,  // the top-level object one member per line, and any object whose members are
          // all objects; everything else on one line (files and --json figures)
};
// Never throws: text that is not UTF-8 is written with U+FFFD in its place.
std::string formatJson(const Json& value, Layout layout = Layout::Line);

}  // namespace imp::json
