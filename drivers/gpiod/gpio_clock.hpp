#pragma once
// Which clock the kernel stamps GPIO line events with, and the conversion to the one
// clock of the runtime (CLOCK_MONOTONIC). Kernels before 5.7 stamp them with
// ktime_get_real_ns() (CLOCK_REALTIME); "gpio: Switch timestamps to ktime_get_ns()"
// (Linus Walleij, merged for v5.7) made them CLOCK_MONOTONIC. A realtime stamp left as
// it is lies decades after monotonic "now", and the switch debouncer, which compares
// stamps with monotonicNowNs(), would never settle. Pure logic, tested without a kernel.
#include <charconv>
#include <optional>
#include <string_view>

#include "hal/clock.hpp"

namespace imp::drivers {

enum class GpioEventClock { Monotonic, Realtime };

// From a kernel release as uname(2) gives it ("6.1.0-13-amd64", "5.4.83-v7l+");
// nothing when it does not start with major.minor.
inline std::optional<GpioEventClock> eventClockForKernel(std::string_view release) {
  int major = 0, minor = 0;
  const char* p = release.data();
  const char* end = p + release.size();
  auto a = std::from_chars(p, end, major);
  if (a.ec != std::errc() || a.ptr == end || *a.ptr != '.') return std::nullopt;
  auto b = std::from_chars(a.ptr + 1, end, minor);
  if (b.ec != std::errc()) return std::nullopt;
  return (major > 5 || (major == 5 && minor >= 7)) ? GpioEventClock::Monotonic : GpioEventClock::Realtime;
}

// An event was stamped a moment ago: the clock whose "now" is nearer its stamp is the
// one it was stamped with. For a release that cannot be read, and to catch a vendor
// kernel with the change backported (or not) against its version number.
inline GpioEventClock nearestClock(TimestampNs stamp, TimestampNs monotonicNow, TimestampNs realtimeNow) {
  const auto distance = [](TimestampNs a, TimestampNs b) { return a > b ? a - b : b - a; };
  return distance(stamp, realtimeNow) < distance(stamp, monotonicNow) ? GpioEventClock::Realtime
                                                                      : GpioEventClock::Monotonic;
}

// `realtimeMinusMonotonic`: CLOCK_REALTIME - CLOCK_MONOTONIC, sampled close to the read.
inline TimestampNs toMonotonic(TimestampNs stamp, GpioEventClock clock, TimestampNs realtimeMinusMonotonic) {
  return clock == GpioEventClock::Realtime ? stamp - realtimeMinusMonotonic : stamp;
}

}  // namespace imp::drivers
