#pragma once
// The operator's web console (issue 28), served by the daemon itself: it has the frames
// (the live view's slot is fed by the frame loop's hook in this process) and the one
// dispatcher of the control socket, so a second process would need a frame transport and
// would be a second client of every command. cpp-httplib does the HTTP; the parts apart from
// HTTP are runtime/console's. See docs/console.md.
#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "hal/result.hpp"
#include "runtime/console/access.hpp"
#include "runtime/console/console_api.hpp"
#include "runtime/console/live_view.hpp"
#include "runtime/console/timeline_feed.hpp"

namespace httplib {
class Server;
struct Request;
struct Response;
}

namespace imp::console {

struct ConsoleOptions {
  std::string address = "127.0.0.1";  // another than loopback: every request needs the token
  int port = 8470;                      // 0: any free port (the one taken is in console.json)
  std::string webRoot;                  // the pages (console/ of the checkout, or installed)
  std::string outDir;                   // the daemon's --out: token, console.json, sessions
};

// The pages: share/imp/console beside the installed binary, else the checkout's console/.
std::string consolePagesDir();

class ConsoleServer {
 public:
  static constexpr std::size_t kMaxBody = 16 * 1024;
  static constexpr std::size_t kMaxStreams = 24;  // live views and event streams at once

  static Result<std::unique_ptr<ConsoleServer>> start(ConsoleOptions options, console::Dispatcher dispatch,
                                                      std::shared_ptr<console::LiveViewSource> live);
  ~ConsoleServer();
  ConsoleServer(const ConsoleServer&) = delete;
  ConsoleServer& operator=(const ConsoleServer&) = delete;

  int port() const { return port_; }
  const std::string& tokenFile() const { return token_.path(); }

 private:
  ConsoleServer(ConsoleOptions options, console::Dispatcher dispatch, std::shared_ptr<console::LiveViewSource> live,
                console::OperatorToken token);
  void routes();
  void apiRoutes();
  bool admit(const httplib::Request& req, httplib::Response& res);  // false: answered here
  Status listen();
  void sessionRoutes();
  void streamRoutes();
  void followSessions();  // the feed thread

  ConsoleOptions options_;
  console::Dispatcher dispatch_;
  std::shared_ptr<console::LiveViewSource> live_;
  console::OperatorToken token_;
  console::TimelineFeed feed_;
  console::RateLimiter requests_{50, 100}, commands_{10, 20};
  std::unique_ptr<httplib::Server> http_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::size_t> streams_{0};
  int port_ = 0;
  std::thread serve_, follow_;
};

}  // namespace imp::console
