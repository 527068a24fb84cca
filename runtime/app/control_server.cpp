#include "runtime/app/control_server.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>

#include "runtime/core/log.hpp"

namespace imp::app {
namespace {

void sendLine(int fd, const std::string& line) {
  const std::string out = line + "\n";
  std::size_t sent = 0;
  while (sent < out.size()) {
    const ssize_t n = send(fd, out.data() + sent, out.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;  // the client went away; nothing to do
    sent += static_cast<std::size_t>(n);
  }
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

Result<std::unique_ptr<ControlServer>> ControlServer::listenAt(const std::string& path, Handler handler) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path)
    return fail(ErrorCode::InvalidArgument, "control socket path '" + path + "' is empty or too long");
  std::memcpy(addr.sun_path, path.c_str(), path.size());
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return fail(ErrorCode::Io, "socket(): " + std::string(std::strerror(errno)));
  unlink(path.c_str());  // a stale socket of an earlier run
  const mode_t old = umask(0117);  // -> mode 0660
  const int bound = bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  umask(old);
  if (bound != 0 || listen(fd, 8) != 0) {
    const std::string why = std::strerror(errno);
    close(fd);
    return fail(ErrorCode::Io, path + ": cannot listen: " + why);
  }
  chmod(path.c_str(), 0660);
  return std::unique_ptr<ControlServer>(new ControlServer(fd, path, std::move(handler)));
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
}

void ControlServer::run() {
  auto log = log::get("control");
  struct Client {
    int fd;
    std::string buffer;
  };
  std::vector<Client> clients;
  std::vector<pollfd> fds;
  for (;;) {
    fds.assign({{wakePipe_[0], POLLIN, 0}, {listenFd_, POLLIN, 0}});
    for (const Client& c : clients) fds.push_back({c.fd, POLLIN, 0});
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      log->error("control socket: poll failed: {}", std::strerror(errno));
      break;
    }
    if (fds[0].revents != 0) break;  // asked to stop
    for (std::size_t i = clients.size(); i-- > 0;) {
      if (fds[i + 2].revents == 0) continue;
      if (!serve(clients[i].fd, clients[i].buffer)) {
        close(clients[i].fd);
        clients.erase(clients.begin() + static_cast<std::ptrdiff_t>(i));
      }
    }
    if (fds[1].revents & POLLIN) {
      const int fd = accept4(listenFd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd >= 0 && clients.size() >= kMaxClients) {
        sendLine(fd, errorReply("too many control connections"));
        close(fd);
      } else if (fd >= 0) {
        clients.push_back({fd, {}});
      }
    }
  }
  for (const Client& c : clients) close(c.fd);
}

bool ControlServer::serve(int fd, std::string& buffer) {
  char chunk[1024];
  const ssize_t n = recv(fd, chunk, sizeof chunk, 0);
  if (n <= 0) return false;
  buffer.append(chunk, static_cast<std::size_t>(n));
  for (std::size_t nl; (nl = buffer.find('\n')) != std::string::npos;) {
    std::string line = buffer.substr(0, nl);
    buffer.erase(0, nl + 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    sendLine(fd, replyTo(line, handler_));
  }
  if (buffer.size() > kMaxLine) {
    sendLine(fd, errorReply("request longer than " + std::to_string(kMaxLine) + " bytes; closing"));
    return false;
  }
  return true;
}

}  // namespace imp::app
