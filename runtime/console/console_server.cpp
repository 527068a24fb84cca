#include "runtime/console/console_server.hpp"

#include <httplib.h>

#include <filesystem>

#include "runtime/core/file_write.hpp"
#include "runtime/core/log.hpp"

namespace imp::console {

std::string consolePagesDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const auto installed = exe.parent_path().parent_path() / "share" / "imp" / "console";
  if (!ec && std::filesystem::is_regular_file(installed / "index.html", ec)) return installed.string();
  return IMP_CONSOLE_SOURCE_DIR;
}

Result<std::unique_ptr<ConsoleServer>> ConsoleServer::start(ConsoleOptions options, console::Dispatcher dispatch,
                                                             std::shared_ptr<console::LiveViewSource> live) {
  std::error_code ec;
  std::filesystem::create_directories(options.outDir, ec);
  if (!std::filesystem::is_regular_file(std::filesystem::path(options.webRoot) / "index.html", ec))
    return fail(ErrorCode::NotFound, "console: no pages in '" + options.webRoot + "' (index.html); give --console-web DIR");
  auto token = console::OperatorToken::create(options.outDir + "/console.token");
  if (!token) return std::unexpected(token.error());
  std::unique_ptr<ConsoleServer> s(new ConsoleServer(std::move(options), std::move(dispatch), std::move(live), std::move(*token)));
  s->routes();
  if (auto listening = s->listen(); !listening) return std::unexpected(listening.error());
  return s;
}

// Bound to the address, its URL and token file in OUT/console.json (how `imp bench console`
// and the operator find it), then served and the sessions followed on threads of their own.
Status ConsoleServer::listen() {
  const ConsoleOptions& o = options_;
  port_ = o.port == 0 ? http_->bind_to_any_port(o.address.c_str()) : (http_->bind_to_port(o.address.c_str(), o.port) ? o.port : -1);
  if (port_ <= 0) return fail(ErrorCode::Io, "console: cannot listen on " + o.address + ":" + std::to_string(o.port));
  const json::Json where = {{"url", "http://" + o.address + ":" + std::to_string(port_) + "/"}, {"token_file", token_.path()}};
  if (auto w = files::writeAtomically(o.outDir + "/console.json", json::formatJson(where) + "\n"); !w) return w;
  serve_ = std::thread([this] { http_->listen_after_bind(); });
  // stop() ends a server that runs: one stopped before it ran would never return.
  for (int i = 0; i < 2000 && !http_->is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  follow_ = std::thread([this] { followSessions(); });
  log::get("console")->info("console at {} (operator token in {})", where["url"].get<std::string>(), token_.path());
  return {};
}

ConsoleServer::ConsoleServer(ConsoleOptions options, console::Dispatcher dispatch,
                             std::shared_ptr<console::LiveViewSource> live, console::OperatorToken token)
    : options_(std::move(options)), dispatch_(std::move(dispatch)), live_(std::move(live)), token_(std::move(token)),
      http_(std::make_unique<httplib::Server>()) {}

ConsoleServer::~ConsoleServer() {
  stopping_ = true;
  http_->stop();
  if (serve_.joinable()) serve_.join();
  if (follow_.joinable()) follow_.join();
}

// Every 50 ms: the session the daemon runs now (its status) and what its timeline gained.
// A session that ended is read to its last line before the next one is followed.
void ConsoleServer::followSessions() {
  while (!stopping_) {
    auto status = json::parseJson(dispatch_({{"cmd", "status"}}), "status");
    std::string dir;
    if (status && status->is_object()) dir = json::getString(*status, "session_dir").value_or("");
    feed_.poll();
    feed_.follow(dir, dir.empty() ? "" : dir + "/timeline.jsonl");
    feed_.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace imp::console
