#pragma once
// The daemon's control socket: a Unix stream socket speaking JSON lines, one request
// object per line ({"cmd": "status"}), one reply object per line. It runs in its own
// thread; a malformed or oversized request gets an error reply, never a crash. Each
// client has its own output buffer and is written without blocking: a client that does
// not read its replies is dropped (its buffer over kMaxPending, or nothing drained for
// kWriteTimeoutMs), and never holds up other clients or a shutdown. A request must be whole
// within kRequestTimeoutMs of its first byte (or of the connection, for a client that sends
// nothing), or the client is closed; and when all kMaxClients places are taken, a newcomer
// takes the place of the longest-idle client - so idle or half-sent connections never lock
// the operator out (issue 30, hostile pass 3, case 22).
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"

namespace imp::control {

// The two reply shapes, one line each: {"ok": true, <fields>} and {"ok": false, "error": ...}.
std::string okReply(const json::Json& fields = json::Json::object());
std::string errorReply(std::string_view message);
// The reply to a file named in a request that did not read: where and what was `expected`,
// never its text (config::withoutFileContent); the whole error goes to the log, which only
// the station's admins read.
std::string unreadableReply(const Error& e, const std::string& path, std::string_view expected);

class ControlServer;

// What became of a client's input after answerRequests: every complete request answered
// (Ok); replies piling up unread, past ControlServer::kMaxPending (Unread); or a request
// line longer than ControlServer::kMaxLine (Oversized). Either of the last closes the client.
enum class Framing { Ok, Unread, Oversized };

class ControlServer {
 public:
  // Returns the reply line (a JSON object, no newline) for one request, a JSON object.
  using Handler = std::function<std::string(const json::Json& request)>;
  static constexpr std::size_t kMaxLine = 4096;
  static constexpr std::size_t kMaxClients = 16;
  static constexpr std::size_t kMaxPending = 64 * 1024;
  static constexpr int kWriteTimeoutMs = 2000;
  static constexpr int kRequestTimeoutMs = 5000;

  // Creates the socket at `path` (mode 0660), replacing a stale one. Refuses a path that
  // is something else than a socket (it would be deleted) and one that another daemon
  // serves (a lock file `path`.lock is held while the server lives).
  static Result<std::unique_ptr<ControlServer>> listenAt(const std::string& path, Handler handler);
  // Serves a listening socket handed over by systemd socket activation.
  static Result<std::unique_ptr<ControlServer>> adopt(int fd, Handler handler);
  ~ControlServer();
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  const std::string& path() const { return path_; }

 private:
  ControlServer(int fd, std::string path, Handler handler);
  struct Client;
  void run();
  bool serve(Client& c);  // false: close this client
  void admit(std::vector<Client>& clients, int fd);
  bool flush(Client& c);  // false: close this client

  int listenFd_;
  int lockFd_ = -1;
  std::string path_;  // empty when adopted (systemd owns the file)
  Handler handler_;
  int wakePipe_[2] = {-1, -1};
  std::thread thread_;
};

// The requests complete in `in` - one a line, "\r\n" welcome, blank lines skipped - each
// answered through `handler` (non-objects and malformed JSON are answered here) with one
// reply line appended to `out`, and removed from `in`. Apart from the socket, so that the
// framing is tested and fuzzed on bytes alone.
Framing answerRequests(std::string& in, std::string& out, const ControlServer::Handler& handler);

}  // namespace imp::control
