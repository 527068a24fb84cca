#pragma once
// Errors are values across the HAL: every fallible call returns Result<T>.
// std::expected needs C++23 mode on GCC 12 (-std=c++2b), which the build sets.
#include <expected>
#include <string>
#include <utility>

namespace imp {

enum class ErrorCode {
  InvalidArgument,  // bad parameter or config value
  InvalidState,     // call not allowed in the device's current lifecycle state
  NotFound,         // unknown backend, missing file, unknown key
  Disconnected,     // device vanished (may come back)
  Timeout,
  Io,
  Unsupported,
  Internal,
};

const char* toString(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::Internal;
  std::string message;
};

template <class T>
using Result = std::expected<T, Error>;
using Status = Result<void>;

inline std::unexpected<Error> fail(ErrorCode code, std::string message) {
  return std::unexpected<Error>(Error{code, std::move(message)});
}

// Prefixes context ("camera 'left': ") to an error travelling up.
inline std::unexpected<Error> withContext(const Error& error, const std::string& context) {
  return std::unexpected<Error>(Error{error.code, context + error.message});
}

}  // namespace imp
