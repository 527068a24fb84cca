#include "runtime/app/systemd_protocol.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <charconv>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string_view>

namespace imp::app {
namespace {

template <class Int>
bool envInt(const char* name, Int& out) {
  const char* v = std::getenv(name);
  if (v == nullptr) return false;
  const std::string_view s(v);
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

bool sdNotify(const std::string& state) {
  const char* path = std::getenv("NOTIFY_SOCKET");
  if (path == nullptr || path[0] == '\0') return false;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::size_t len = std::strlen(path);
  if (len >= sizeof addr.sun_path) return false;
  std::memcpy(addr.sun_path, path, len);
  if (addr.sun_path[0] == '@') addr.sun_path[0] = '\0';  // abstract namespace
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  const auto addrLen = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + len);
  const bool ok = sendto(fd, state.data(), state.size(), MSG_NOSIGNAL, reinterpret_cast<sockaddr*>(&addr), addrLen) ==
                  static_cast<ssize_t>(state.size());
  close(fd);
  return ok;
}

TimestampNs watchdogIntervalNs() {
  long long usec = 0, pid = 0;
  if (!envInt("WATCHDOG_USEC", usec) || usec <= 0) return 0;
  if (envInt("WATCHDOG_PID", pid) && pid != getpid()) return 0;
  return static_cast<TimestampNs>(usec) * 1000;
}

std::vector<int> listenFds() {
  long long pid = 0;
  int count = 0;
  if (!envInt("LISTEN_PID", pid) || pid != getpid() || !envInt("LISTEN_FDS", count) || count <= 0) return {};
  std::vector<int> fds;
  for (int fd = 3; fd < 3 + count; ++fd) {
    fcntl(fd, F_SETFD, FD_CLOEXEC);
    fds.push_back(fd);
  }
  return fds;
}

}  // namespace imp::app
