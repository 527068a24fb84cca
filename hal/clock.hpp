#pragma once
// One clock everywhere: CLOCK_MONOTONIC nanoseconds (V4L2 buffer timestamps use it too).
#include <cstdint>
#include <ctime>

namespace imp {

using TimestampNs = std::int64_t;

inline TimestampNs monotonicNowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<TimestampNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

constexpr TimestampNs secondsToNs(double s) { return static_cast<TimestampNs>(s * 1e9); }
constexpr double nsToSeconds(TimestampNs ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace imp
