#include "runtime/control/control_server.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstring>

#include "hal/clock.hpp"
#include "runtime/core/allowed_roots.hpp"
#include "runtime/core/log.hpp"

namespace imp::control {
namespace {

// Best effort, for the one line to a client refused at accept.
void sendLine(int fd, const std::string& line) {
  const std::string out = line + "\n";
  (void)!send(fd, out.data(), out.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

// The path may be absent or a (stale) socket; anything else is not ours to delete.
Status checkSocketPath(const std::string& path) {
  struct stat st {};
  if (lstat(path.c_str(), &st) != 0) return {};
  if (S_ISSOCK(st.st_mode)) return {};
  return fail(ErrorCode::InvalidArgument, path + ": exists and is not a socket; refusing to replace it (give --socket "
                                                 "a path of its own)");
}

// One daemon per socket: the lock is held until the process ends or the server goes.
Result<int> lockSocketPath(const std::string& path) {
  const std::string lock = path + ".lock";
  const int fd = open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) return fail(ErrorCode::Io, lock + ": cannot create the lock file: " + std::strerror(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    return fail(ErrorCode::InvalidState, path + ": another imp daemon serves this socket (" + lock + " is locked)");
  }
  return fd;
}

// The handler sees objects only; anything else is answered here.
std::string replyTo(const std::string& line, const ControlServer::Handler& handler) {
  auto request = json::parseJson(line, "malformed request");
  if (!request) return errorReply(request.error().message);
  if (!request->is_object()) return errorReply("malformed request: expected an object, not " + json::kindOf(*request));
  return handler(*request);
}

}  // namespace

std::string okReply(const json::Json& fields) {
  json::Json reply = {{"ok", true}};
  reply.update(fields);
  return json::formatJson(reply);
}

std::string errorReply(std::string_view message) {
  return json::formatJson({{"ok", false}, {"error", std::string(message)}});
}

std::string unreadableReply(const Error& e, const std::string& path, std::string_view expected) {
  log::get("daemon")->warn("{}", e.message);
  return errorReply(config::withoutFileContent(e, path, expected).message);
}

Result<std::unique_ptr<ControlServer>> ControlServer::listenAt(const std::string& path, Handler handler) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path)
    return fail(ErrorCode::InvalidArgument, "control socket path '" + path + "' is empty or too long");
  std::memcpy(addr.sun_path, path.c_str(), path.size());
  if (auto s = checkSocketPath(path); !s) return std::unexpected(s.error());
  auto lock = lockSocketPath(path);
  if (!lock) return std::unexpected(lock.error());
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    close(*lock);
    return fail(ErrorCode::Io, "socket(): " + std::string(std::strerror(errno)));
  }
  unlink(path.c_str());  // a stale socket of an earlier run: we hold the lock
  const mode_t old = umask(0117);  // -> mode 0660
  const int bound = bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  umask(old);
  if (bound != 0 || listen(fd, 8) != 0) {
    const std::string why = std::strerror(errno);
    close(fd);
    close(*lock);
    return fail(ErrorCode::Io, path + ": cannot listen: " + why);
  }
  chmod(path.c_str(), 0660);
  std::unique_ptr<ControlServer> server(new ControlServer(fd, path, std::move(handler)));
  server->lockFd_ = *lock;
  return server;
}

Result<std::unique_ptr<ControlServer>> ControlServer::adopt(int fd, Handler handler) {
  int type = 0;
  socklen_t len = sizeof type;
  if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_STREAM)
    return fail(ErrorCode::InvalidArgument, "socket activation: descriptor " + std::to_string(fd) + " is not a stream socket");
  return std::unique_ptr<ControlServer>(new ControlServer(fd, "", std::move(handler)));
}

ControlServer::ControlServer(int fd, std::string path, Handler handler)
    : listenFd_(fd), path_(std::move(path)), handler_(std::move(handler)) {
  if (pipe2(wakePipe_, O_CLOEXEC) != 0) wakePipe_[0] = wakePipe_[1] = -1;
  thread_ = std::thread([this] { run(); });
}

ControlServer::~ControlServer() {
  if (wakePipe_[1] >= 0) (void)!write(wakePipe_[1], "x", 1);
  if (thread_.joinable()) thread_.join();
  for (int fd : wakePipe_)
    if (fd >= 0) close(fd);
  close(listenFd_);
  if (!path_.empty()) unlink(path_.c_str());
  if (lockFd_ >= 0) close(lockFd_);  // the lock file stays: removing it would race a new daemon
}

struct ControlServer::Client {
  int fd = -1;
  std::string in, out;       // bytes after the last request line; replies not yet sent
  TimestampNs stalledSince = 0;  // when `out` last failed to drain fully (0: it did)
  // Since when a request is awaited whole: its first byte, or the connection's start for a
  // client that has sent nothing yet (0: none is pending - all it sent is answered).
  TimestampNs pendingSince = 0;
  TimestampNs lastActive = 0;  // its last byte in or its connection: for the longest-idle
};

// A newcomer always gets in: when every place is taken, the longest-idle client is closed
// (told why) to make room, since a client that holds a place without asking anything is
// worth less than an operator who has a request to make.
void ControlServer::admit(std::vector<Client>& clients, int fd) {
  const TimestampNs now = monotonicNowNs();
  if (clients.size() >= kMaxClients) {
    auto idlest = std::min_element(clients.begin(), clients.end(),
                                   [](const Client& a, const Client& b) { return a.lastActive < b.lastActive; });
    log::get("control")->warn("control socket: all {} places taken; closing the longest-idle client", kMaxClients);
    sendLine(idlest->fd, errorReply("closing the longest-idle of " + std::to_string(kMaxClients) +
                                    " control connections, to let a new one in"));
    close(idlest->fd);
    clients.erase(idlest);
  }
  clients.push_back({fd, {}, {}, 0, now, now});
}

void ControlServer::run() {
  auto log = log::get("control");
  std::vector<Client> clients;
  std::vector<pollfd> fds;
  constexpr TimestampNs requestTimeoutNs = TimestampNs{kRequestTimeoutMs} * 1'000'000;
  for (;;) {
    fds.assign({{wakePipe_[0], POLLIN, 0}, {listenFd_, POLLIN, 0}});
    for (const Client& c : clients) fds.push_back({c.fd, static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
    if (poll(fds.data(), fds.size(), 200) < 0) {
      if (errno == EINTR) continue;
      log->error("control socket: poll failed: {}", std::strerror(errno));
      break;
    }
    if (fds[0].revents != 0) break;  // asked to stop
    for (std::size_t i = clients.size(); i-- > 0;) {
      Client& c = clients[i];
      const short re = fds[i + 2].revents;
      bool keep = true;
      if (re & (POLLIN | POLLHUP | POLLERR)) keep = serve(c);
      if (keep) keep = flush(c);
      if (keep && c.pendingSince != 0 && monotonicNowNs() - c.pendingSince > requestTimeoutNs) {
        sendLine(c.fd, errorReply("no whole request within " + std::to_string(kRequestTimeoutMs / 1000) +
                                  " s (one JSON object a line); closing"));
        keep = false;
      }
      if (!keep) {
        close(c.fd);
        clients.erase(clients.begin() + static_cast<std::ptrdiff_t>(i));
      }
    }
    if (fds[1].revents & POLLIN) {
      const int fd = accept4(listenFd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
      if (fd >= 0) admit(clients, fd);
    }
  }
  for (const Client& c : clients) close(c.fd);
}

bool ControlServer::serve(Client& c) {
  char chunk[1024];
  const ssize_t n = recv(c.fd, chunk, sizeof chunk, 0);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return true;
  if (n <= 0) return false;
  c.lastActive = monotonicNowNs();
  if (c.in.empty() && c.pendingSince == 0) c.pendingSince = c.lastActive;
  c.in.append(chunk, static_cast<std::size_t>(n));
  switch (answerRequests(c.in, c.out, handler_)) {
    case Framing::Ok:
      if (c.in.empty()) c.pendingSince = 0;  // all it sent is answered: idle, not late
      return true;
    case Framing::Unread:
      log::get("control")->warn("control socket: dropping a client that does not read its replies");
      return false;
    case Framing::Oversized:
      c.out += errorReply("request longer than " + std::to_string(kMaxLine) + " bytes; closing") + "\n";
      (void)flush(c);
      return false;
  }
  return false;
}

bool ControlServer::flush(Client& c) {
  while (!c.out.empty()) {
    const ssize_t n = send(c.fd, c.out.data(), c.out.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      c.out.erase(0, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) break;
    return false;  // the client went away
  }
  if (c.out.empty()) {
    c.stalledSince = 0;
    return true;
  }
  const TimestampNs now = monotonicNowNs();
  if (c.stalledSince == 0) c.stalledSince = now;
  if (now - c.stalledSince < static_cast<TimestampNs>(kWriteTimeoutMs) * 1'000'000) return true;
  log::get("control")->warn("control socket: dropping a client whose replies did not drain for {} ms", kWriteTimeoutMs);
  return false;
}

Framing answerRequests(std::string& in, std::string& out, const ControlServer::Handler& handler) {
  for (std::size_t nl; (nl = in.find('\n')) != std::string::npos;) {
    // A line is measured whole, not per read: one that ends within the read that took it past
    // the limit was answered before (issue 30, second pass).
    if (nl > ControlServer::kMaxLine) return Framing::Oversized;
    std::string line = in.substr(0, nl);
    in.erase(0, nl + 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    out += replyTo(line, handler) + "\n";
    if (out.size() > ControlServer::kMaxPending) return Framing::Unread;
  }
  return in.size() > ControlServer::kMaxLine ? Framing::Oversized : Framing::Ok;
}

}  // namespace imp::control
