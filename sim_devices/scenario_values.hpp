#pragma once
// Values the scenario's sections share: colours and strictly positive sizes, each
// checked where it is read so that the error names the file, line and key.
#include <array>
#include <cstdint>
#include <string_view>

#include "hal/param_tree.hpp"

namespace imp::sim {

using Rgb = std::array<std::uint8_t, 3>;

// `key: [r, g, b]` (0..255), or `fallback` when absent.
Result<Rgb> parseRgb(const ParamNode& node, std::string_view key, Rgb fallback);
// `key: x` with x > 0, or `fallback` when absent.
Result<double> positive(const ParamNode& node, std::string_view key, double fallback);

}  // namespace imp::sim
