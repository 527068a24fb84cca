#include "runtime/behavior/state_plausibility.hpp"

#include <cmath>
#include <cstdio>

#include "runtime/behavior/wire_layout.hpp"

namespace imp::behavior {
namespace {

// What is wrong with `v` as the state `s` says it may be; empty when nothing.
std::string problem(double v, const StateBinding& s, ElementType type) {
  const ValueDeclaration& d = s.value;
  const bool floating = type == ElementType::Double || type == ElementType::Single;
  if (floating && v != 0 && std::abs(v) < 1e-300) return "a denormal, as bytes in the wrong order decode";
  if (floating && std::abs(v) > 1e15) return "beyond 1e15, as bytes in the wrong order or place decode";
  if ((d.min && v < *d.min) || (d.max && v > *d.max)) return "outside " + rangeText(d);
  const bool whole = d.type == ValueType::Integer || d.type == ValueType::Boolean;
  if (whole && std::abs(v - std::round(v)) > 1e-9) return std::string("not a whole number, as a ") + toString(d.type) + " is";
  return {};
}

}  // namespace

std::string implausibleState(std::span<const double> values, const std::vector<StateBinding>& states,
                             ElementType type) {
  for (std::size_t k = 0; k < values.size() && k < states.size(); ++k) {
    const std::string why = problem(values[k], states[k], type);
    if (why.empty()) continue;
    char value[32];
    std::snprintf(value, sizeof value, "%.6g", values[k]);
    return "element " + std::to_string(k + 1) + " (" + states[k].state + ") = " + value + ", " + why;
  }
  return {};
}

}  // namespace imp::behavior
