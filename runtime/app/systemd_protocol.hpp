#pragma once
// The systemd side of `imp daemon`, through libsystemd: sd_notify (READY=1, WATCHDOG=1,
// STATUS=..., STOPPING=1 to $NOTIFY_SOCKET), the watchdog period ($WATCHDOG_USEC) and
// socket activation ($LISTEN_PID / $LISTEN_FDS). Outside systemd each is a no-op.
#include <string>
#include <vector>

#include "hal/clock.hpp"

namespace imp::app {

// Sends `state` to the service manager; false when not run under one (no $NOTIFY_SOCKET).
bool sdNotify(const std::string& state);
// The watchdog period systemd expects pings within, or 0 when off.
TimestampNs watchdogIntervalNs();
// Listening descriptors passed by socket activation (empty when none were passed to us).
std::vector<int> listenFds();

}  // namespace imp::app
