#pragma once
// The two systemd protocols the daemon speaks, without libsystemd: sd_notify
// (a datagram to $NOTIFY_SOCKET: READY=1, WATCHDOG=1, STATUS=..., STOPPING=1) and
// socket activation ($LISTEN_PID / $LISTEN_FDS, descriptors from 3).
#include <string>
#include <vector>

#include "hal/clock.hpp"

namespace imp::app {

// Sends `state` to the service manager; false when not run under one (no $NOTIFY_SOCKET).
bool sdNotify(const std::string& state);
// The watchdog period systemd expects pings within ($WATCHDOG_USEC), or 0 when off.
TimestampNs watchdogIntervalNs();
// Listening descriptors passed by socket activation (empty when none were passed to us).
std::vector<int> listenFds();

}  // namespace imp::app
