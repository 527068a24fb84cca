#include "runtime/behavior/json_lines.hpp"

#include <cmath>

#include "runtime/core/json.hpp"

namespace imp::behavior {

namespace {

using json::Json;

// A value the link carries: a number, or true/false as 1/0; null leaves it unchanged.
Result<std::optional<double>> scalarOf(const Json& value, const std::string& where) {
  if (value.is_number()) return std::optional<double>(value.get<double>());
  if (value.is_boolean()) return std::optional<double>(value.get<bool>() ? 1.0 : 0.0);
  if (value.is_null()) return std::optional<double>();
  return fail(ErrorCode::InvalidArgument,
              "JSON line: " + where + ": expected a number, true, false or null, not " + json::kindOf(value));
}

}  // namespace

std::string encodeJsonLine(std::string_view key, std::optional<std::uint64_t> seq,
                           const std::vector<std::string>& names, std::span<const double> values) {
  Json line = Json::object();
  if (seq) line["seq"] = *seq;
  Json& named = line[std::string(key)] = Json::object();
  // A non-finite value has no JSON text; the model gets 0 rather than a line it cannot parse.
  for (std::size_t k = 0; k < names.size() && k < values.size(); ++k)
    named[names[k]] = json::number(std::isfinite(values[k]) ? values[k] : 0.0);
  return json::formatJson(line, json::Layout::Wire) + "\n";
}

Result<JsonFrame> parseJsonLine(std::string_view line, std::string_view key) {
  if (line.size() > kMaxJsonLine) return fail(ErrorCode::InvalidArgument, "JSON line of " + std::to_string(line.size()) + " bytes is oversized");
  auto doc = json::parseJson(line, "JSON line");
  if (!doc) return std::unexpected(doc.error());
  if (!doc->is_object()) return fail(ErrorCode::InvalidArgument, "JSON line: expected an object, not " + json::kindOf(*doc));
  JsonFrame frame;
  if (const auto seq = doc->find("seq"); seq != doc->end()) {
    auto v = scalarOf(*seq, "seq");
    if (!v) return std::unexpected(v.error());
    frame.seq = *v;
  }
  const auto named = doc->find(std::string(key));
  if (named == doc->end()) return fail(ErrorCode::InvalidArgument, "JSON line has no \"" + std::string(key) + "\" object");
  if (!named->is_object())
    return fail(ErrorCode::InvalidArgument, "JSON line: " + std::string(key) + ": expected an object, not " + json::kindOf(*named));
  for (auto it = named->begin(); it != named->end(); ++it) {
    auto v = scalarOf(it.value(), std::string(key) + "." + it.key());
    if (!v) return std::unexpected(v.error());
    if (*v) frame.values.emplace_back(it.key(), **v);
  }
  return frame;
}

}  // namespace imp::behavior
