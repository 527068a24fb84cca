#include "runtime/app/systemd_protocol.hpp"

#include <systemd/sd-daemon.h>

#include <cstdint>
#include <cstring>

#include "runtime/core/log.hpp"

namespace imp::app {

bool sdNotify(const std::string& state) { return sd_notify(0, state.c_str()) > 0; }

TimestampNs watchdogIntervalNs() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) <= 0) return 0;
  return static_cast<TimestampNs>(usec) * 1000;
}

std::vector<int> listenFds() {
  // Unset: a process the daemon starts must not take these descriptors for its own.
  const int count = sd_listen_fds(1);
  if (count < 0) log::get("daemon")->warn("socket activation ignored: {}", std::strerror(-count));
  std::vector<int> fds;
  for (int k = 0; k < count; ++k) fds.push_back(SD_LISTEN_FDS_START + k);
  return fds;
}

}  // namespace imp::app
