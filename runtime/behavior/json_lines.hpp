#pragma once
// The "jsonl" wire format of the TCP link, for tools other than Simulink: one JSON object per
// line, values by name rather than by position.
//   runtime -> model: {"seq":12,"events":{"power":3,"speed":120}}   (every event, cumulative)
//   model -> runtime: {"seq":12,"state":{"mode":1,"timer":3}}       (names missing: unchanged)
// nlohmann-json parses them; other members of a line are ignored, whatever they hold.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hal/result.hpp"

namespace imp::behavior {

inline constexpr std::size_t kMaxJsonLine = 64 * 1024;  // a longer line is oversized: the connection closes

std::string encodeJsonLine(std::string_view key, std::optional<std::uint64_t> seq,
                           const std::vector<std::string>& names, std::span<const double> values);

struct JsonFrame {
  std::optional<double> seq;
  std::vector<std::pair<std::string, double>> values;  // of the `key` object, in line order
};
// Malformed JSON gives the byte offset in the line; a value of the wrong type names its key.
Result<JsonFrame> parseJsonLine(std::string_view line, std::string_view key);

}  // namespace imp::behavior
