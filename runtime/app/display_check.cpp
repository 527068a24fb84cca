#include "runtime/app/display_check.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace imp::app {

std::string displayProblem() {
  const char* x = std::getenv("DISPLAY");
  if (x == nullptr || *x == '\0') return "no display ($DISPLAY is not set)";
  const std::string display = x;
  if (display[0] != ':') return {};  // host:N - a remote server, Qt will tell
  const std::string number = display.substr(1, display.find('.') - 1);
  const std::string path = "/tmp/.X11-unix/X" + number;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path.c_str());
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  const bool ok = fd >= 0 && connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  if (fd >= 0) close(fd);
  if (!ok) return "the display " + display + " does not answer (" + path + ")";
  return {};
}

}  // namespace imp::app
