#include "runtime/behavior/fmu_values.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace imp::behavior {

namespace {

std::string who(const ScalarVariable& v) {
  return std::string("variable '") + v.name + "' (" + toString(v.causality) + ", " + toString(v.variability) + " " +
         toString(v.type) + ")";
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.16g", v);
  return buf;
}

}  // namespace

Status checkSettable(const ScalarVariable& v, bool initialized) {
  if (v.variability == Variability::Constant) return fail(ErrorCode::InvalidArgument, who(v) + " is a constant: it is never set");
  switch (v.causality) {
    case Causality::Input: return {};
    case Causality::Parameter:
      if (v.variability == Variability::Fixed && initialized)
        return fail(ErrorCode::InvalidArgument,
                  who(v) + " can be set only before initialization ends (FMI 2.0: a fixed parameter does not change "
                           "while stepping)");
      return {};
    case Causality::CalculatedParameter:
    case Causality::Independent:
      return fail(ErrorCode::InvalidArgument, who(v) + " is computed by the FMU: it is never set");
    case Causality::Output:
    case Causality::Local:
      if (!initialized && v.initial && *v.initial == "exact") return {};
      return fail(ErrorCode::InvalidArgument, who(v) + " is computed by the FMU, not an input or parameter" +
                                                  (initialized ? "" : " with initial=\"exact\""));
  }
  return {};
}

Result<double> checkValue(const ScalarVariable& v, double value) {
  if (!std::isfinite(value)) return fail(ErrorCode::InvalidArgument, who(v) + ": " + num(value) + " is not a finite number");
  switch (v.type) {
    case VarType::Real:
    case VarType::String: return value;
    case VarType::Boolean:
      if (value != 0.0 && value != 1.0)
        return fail(ErrorCode::InvalidArgument, who(v) + ": " + num(value) + " is not a Boolean (0/1, true/false)");
      return value;
    case VarType::Integer:
    case VarType::Enumeration: break;
  }
  const double rounded = std::round(value);
  constexpr double lo = std::numeric_limits<std::int32_t>::min(), hi = std::numeric_limits<std::int32_t>::max();
  if (rounded < lo || rounded > hi)
    return fail(ErrorCode::InvalidArgument, who(v) + ": " + num(value) + " is outside the 32-bit Integer range " + num(lo) +
                                                ".." + num(hi));
  if ((v.min && rounded < *v.min) || (v.max && rounded > *v.max))
    return fail(ErrorCode::InvalidArgument, who(v) + ": " + num(value) + " is outside its declared range " +
                                                (v.min ? num(*v.min) : "") + ".." + (v.max ? num(*v.max) : ""));
  return rounded;
}

Result<double> parseValue(const ScalarVariable& v, const std::string& text) {
  switch (v.type) {
    case VarType::Boolean:
      if (text == "true" || text == "1") return 1.0;
      if (text == "false" || text == "0") return 0.0;
      return fail(ErrorCode::InvalidArgument, who(v) + ": '" + text + "' is not a Boolean (true, false, 1 or 0)");
    case VarType::Integer:
    case VarType::Enumeration: {
      long long n = 0;
      const char* end = text.data() + text.size();
      auto [ptr, ec] = std::from_chars(text.data() + (text.starts_with('+') ? 1 : 0), end, n);
      if (ec == std::errc::result_out_of_range)
        return fail(ErrorCode::InvalidArgument, who(v) + ": " + text + " is outside the 32-bit Integer range");
      if (text.empty() || ec != std::errc{} || ptr != end)
        return fail(ErrorCode::InvalidArgument, who(v) + ": '" + text + "' is not an integer");
      return checkValue(v, static_cast<double>(n));
    }
    case VarType::Real: {
      char* end = nullptr;
      const double x = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0') return fail(ErrorCode::InvalidArgument, who(v) + ": '" + text + "' is not a number");
      return checkValue(v, x);
    }
    case VarType::String: break;
  }
  return fail(ErrorCode::InvalidArgument, who(v) + " takes text, not a number");
}

}  // namespace imp::behavior
