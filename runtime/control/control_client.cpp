#include "runtime/control/control_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "hal/clock.hpp"

namespace imp::control {
namespace {

// The reply is a line; a daemon that never ends it is given up on at the deadline.
Result<std::string> readLine(int fd, TimestampNs deadline, const std::string& path) {
  std::string line;
  char chunk[4096];
  for (;;) {
    const TimestampNs now = monotonicNowNs();
    if (now >= deadline) return fail(ErrorCode::Timeout, path + ": no reply from the daemon in time");
    pollfd p{fd, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>((deadline - now) / 1'000'000) + 1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = recv(fd, chunk, sizeof chunk, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return fail(ErrorCode::Io, path + ": the daemon closed the connection without a reply");
    line.append(chunk, static_cast<std::size_t>(n));
    if (const auto nl = line.find('\n'); nl != std::string::npos) return line.substr(0, nl);
  }
}

}  // namespace

Result<std::string> defaultSocketPath(bool create) {
  std::string dir;
  if (const char* xdg = std::getenv("XDG_RUNTIME_DIR"); xdg != nullptr && xdg[0] != '\0')
    dir = std::string(xdg) + "/imp";
  else if (geteuid() == 0)
    dir = "/run/imp";
  else
    return fail(ErrorCode::InvalidArgument,
                "no place for the control socket: XDG_RUNTIME_DIR is not set and this is not root; pass --socket PATH");
  if (create && mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
    return fail(ErrorCode::Io, dir + ": cannot create the control socket's folder: " + std::strerror(errno));
  return dir + "/control.sock";
}

Result<json::Json> sendRequest(const std::string& path, const json::Json& request, int timeoutMs) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path)
    return fail(ErrorCode::InvalidArgument, "control socket path '" + path + "' is empty or too long");
  std::memcpy(addr.sun_path, path.c_str(), path.size());
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return fail(ErrorCode::Io, std::string("socket(): ") + std::strerror(errno));
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const std::string why = std::strerror(errno);
    close(fd);
    return fail(ErrorCode::Io, path + ": cannot reach the daemon: " + why + " (is `imp daemon` running on this socket?)");
  }
  const std::string line = json::formatJson(request, json::Layout::Wire) + "\n";
  const TimestampNs deadline = monotonicNowNs() + static_cast<TimestampNs>(timeoutMs) * 1'000'000;
  std::size_t sent = 0;
  while (sent < line.size()) {
    const ssize_t n = send(fd, line.data() + sent, line.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      close(fd);
      return fail(ErrorCode::Io, path + ": sending the request failed: " + std::strerror(errno));
    }
    sent += static_cast<std::size_t>(n);
  }
  auto reply = readLine(fd, deadline, path);
  close(fd);
  if (!reply) return std::unexpected(reply.error());
  auto parsed = json::parseJson(*reply, path + ": the daemon's reply");
  if (!parsed) return std::unexpected(parsed.error());
  if (!parsed->is_object() || !parsed->contains("ok") || !(*parsed)["ok"].is_boolean())
    return fail(ErrorCode::Io, path + ": the daemon's reply has no \"ok\"");
  return parsed;
}

CtlOutput presentReply(const json::Json& reply, bool asJson) {
  CtlOutput o;
  const bool ok = reply.value("ok", false);
  o.exitCode = ok ? kCtlOk : kCtlRefused;
  if (asJson) {
    o.out = json::formatJson(reply) + "\n";
    return o;
  }
  if (!ok) {
    const auto error = reply.find("error");
    o.err = (error != reply.end() && error->is_string() ? error->get<std::string>() : json::formatJson(reply)) + "\n";
    return o;
  }
  for (const auto& [key, value] : reply.items()) {
    if (key == "ok") continue;
    o.out += key + ": " + (value.is_string() ? value.get<std::string>() : json::formatJson(value)) + "\n";
  }
  if (o.out.empty()) o.out = "ok\n";
  return o;
}

}  // namespace imp::control
