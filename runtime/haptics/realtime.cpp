#include "runtime/haptics/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstring>

namespace imp::haptics {

bool makeRealtime(std::thread& thread, int priority, std::string& why) {
  sched_param param{};
  param.sched_priority = std::clamp(priority, sched_get_priority_min(SCHED_FIFO), sched_get_priority_max(SCHED_FIFO));
  const int rc = pthread_setschedparam(thread.native_handle(), SCHED_FIFO, &param);
  if (rc == 0) return true;
  why = std::string("SCHED_FIFO ") + std::to_string(param.sched_priority) + " refused: " + std::strerror(rc);
  return false;
}

bool lockAllMemory(std::string& why) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return true;
  why = std::string("mlockall refused: ") + std::strerror(errno);
  return false;
}

}  // namespace imp::haptics
