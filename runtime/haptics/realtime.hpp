#pragma once
// Real-time scheduling for the haptic threads where the system permits it: SCHED_FIFO
// (needs CAP_SYS_NICE or an rtprio limit) and memory locked (mlockall: no page fault in
// a tick). Where it is refused the loops run best effort; the caller warns once.
#include <string>
#include <thread>

namespace imp::haptics {

struct RealtimeSettings {
  bool enabled = true;
  int priority = 80;  // the servo's; physics runs 10 below, the watchdog 5 above
  bool lockMemory = true;
};

// SCHED_FIFO at `priority` for a running thread; false with the reason in `why`.
bool makeRealtime(std::thread& thread, int priority, std::string& why);
// mlockall(MCL_CURRENT | MCL_FUTURE); false with the reason in `why`.
bool lockAllMemory(std::string& why);

}  // namespace imp::haptics
