#include "runtime/study/timeline_fields.hpp"

#include <cmath>

namespace imp::study {

using json::Json;

std::unexpected<Error> keyError(const Json& j, const char* key, const std::string& expected, const std::string& where) {
  const std::string kind = json::getString(j, "kind").value_or("");
  const auto it = j.find(key);
  // A number where a number is expected is out of range; anywhere else it is the wrong type.
  const bool range = it != j.end() && it->is_number() && expected.find("number") != std::string::npos;
  return fail(ErrorCode::InvalidArgument, where + (kind.empty() ? "" : kind + ": ") + "\"" + key + "\" " +
                                              (it == j.end() ? "missing"
                                               : range       ? "is out of range"
                                                             : "is " + json::kindOf(*it)) + ", " +
                                              expected + " expected");
}

Result<std::string> stringAt(const Json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_string()) return keyError(j, key, "a string", where);
  return it->get<std::string>();
}

Result<double> numberAt(const Json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number() || !(it->get<double>() >= 0 && it->get<double>() <= kMaxTimelineNumber))
    return keyError(j, key, "a number in [0, 1e6]", where);
  return it->get<double>();
}

Result<std::string> optionalStringAt(const Json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) return std::string();
  return stringAt(j, key, where);
}

Result<double> optionalSignedAt(const Json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) return 0.0;
  if (!it->is_number() || !(std::fabs(it->get<double>()) <= kMaxTimelineNumber))
    return keyError(j, key, "a number in [-1e6, 1e6]", where);
  return it->get<double>();
}

Result<std::int64_t> optionalCountAt(const Json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) return std::int64_t{-1};
  if (!(it->is_number_integer() && it->get<std::int64_t>() >= 0 && it->get<std::int64_t>() <= kMaxTimelineNumber))
    return keyError(j, key, "a whole number in [0, 1e6]", where);
  return it->get<std::int64_t>();
}

}  // namespace imp::study
