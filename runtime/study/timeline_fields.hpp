#pragma once
// The typed members of one timeline line, as every timeline reader (the report, `imp
// replay`) takes them: a member of the wrong type or out of range is an error naming
// "file:line: ", the line's kind and the key, never an exception from the JSON library
// (issue 30, hostile pass 3, case 17: "t":"3" aborted `imp replay`).
#include <cstdint>
#include <string>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"

namespace imp::study {

// Bounds of what a timeline's numbers may be: a task's time within a few times the study
// file's longest limit (86400 s), errors and answers of any scale people use. Past them
// the statistics' sums of squares overflow to infinity and Boost.Math's distributions
// throw (issue 30: "time_s": 1e200, an answer of 1e300).
inline constexpr double kMaxTimelineNumber = 1e6;

// "file:7: task_end: \"time_s\" missing, a number in [0, 1e6] expected"
std::unexpected<Error> keyError(const json::Json& j, const char* key, const std::string& expected,
                                const std::string& where);

Result<std::string> stringAt(const json::Json& j, const char* key, const std::string& where);
// A number in [0, kMaxTimelineNumber].
Result<double> numberAt(const json::Json& j, const char* key, const std::string& where);

// Members a line may leave out: absent gives the fallback, present of another type the error.
Result<std::string> optionalStringAt(const json::Json& j, const char* key, const std::string& where);
// A number in [-kMaxTimelineNumber, kMaxTimelineNumber] (an answer on any scale).
Result<double> optionalSignedAt(const json::Json& j, const char* key, const std::string& where);
// A whole number in [0, kMaxTimelineNumber]; absent is -1 (a mark's number, an index).
Result<std::int64_t> optionalCountAt(const json::Json& j, const char* key, const std::string& where);

}  // namespace imp::study
