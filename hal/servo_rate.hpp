#pragma once
// The one check of a haptic servo rate, for every reader of one: a device's nominal
// `servo_hz` (sim, falcon, openhaptics), `haptics.servo_hz` and the rate the loop resolves
// from the two. Below 500 Hz contact feels soft and unstable; no device runs above
// 10 kHz, and the loop keeps history_s x rate samples, sized before it starts - 1e9 Hz
// asked for gigabytes and ended in bad_alloc (issue 30).
#include <string>
#include <string_view>

#include "hal/param_tree.hpp"

namespace imp {

inline constexpr double kMinServoHz = 500, kMaxServoHz = 10000;

inline bool servoHzInRange(double hz) { return hz >= kMinServoHz && hz <= kMaxServoHz; }

inline std::string servoHzRangeText() { return "must be within [500, 10000] Hz"; }

// node[key] (or `fallback` when absent) as a servo rate; with `zeroMeansDevice`, 0 is
// also taken: "the device's nominal rate".
inline Result<double> readServoHz(const ParamNode& node, std::string_view key, double fallback,
                                  bool zeroMeansDevice = false) {
  auto hz = node.getOr<double>(key, fallback);
  if (!hz) return hz;
  if (servoHzInRange(*hz) || (zeroMeansDevice && *hz == 0)) return hz;
  return node.find(key)->error(servoHzRangeText() + (zeroMeansDevice ? " (or 0: the device's rate)" : ""));
}

}  // namespace imp
