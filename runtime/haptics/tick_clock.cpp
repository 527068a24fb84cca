#include "runtime/haptics/tick_clock.hpp"

#include <cerrno>
#include <ctime>

namespace imp::haptics {

bool MonotonicTickClock::sleepUntil(TimestampNs due) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(due / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(due % 1'000'000'000);
  // An absolute deadline: a late wake-up does not push every later tick back.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  return true;
}

}  // namespace imp::haptics
