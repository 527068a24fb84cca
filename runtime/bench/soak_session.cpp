#include "runtime/bench/soak_session.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "runtime/control/control_client.hpp"

namespace imp::bench {

SoakSession::SoakSession(const std::string& configPath, const std::string& dir)
    : dir_(dir), desk_({configPath, dir, {}}) {}

Result<std::unique_ptr<SoakSession>> SoakSession::open(const std::string& configPath, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return fail(ErrorCode::Io, dir + ": " + ec.message());
  std::unique_ptr<SoakSession> s(new SoakSession(configPath, dir));
  auto server = control::ControlServer::listenAt(dir + "/control.sock", [desk = &s->desk_](const json::Json& request) {
    const std::string cmd = json::getString(request, "cmd").value_or("");
    if (cmd == "status") {
      json::Json fields = json::Json::object();
      desk->statusFields(fields);
      return control::okReply(fields);
    }
    return control::errorReply("bench soak serves status only");
  });
  if (!server) return std::unexpected(server.error());
  s->server_ = std::move(*server);
  const json::Json started = json::parseJson(s->desk_.start({{"cmd", "start-session"}, {"name", "soak"}}), "start-session")
                                 .value_or(json::Json());
  if (started.value("ok", false) != true)
    return fail(ErrorCode::Internal, "bench soak: the session did not start: " + started.dump());
  s->client_ = std::thread([p = s.get()] { p->poll(); });
  return s;
}

SoakSession::~SoakSession() {
  stop_ = true;
  if (client_.joinable()) client_.join();
}

// The status every 100 ms, as a page of the console or `imp ctl status` would ask.
void SoakSession::poll() {
  const std::string socket = dir_ + "/control.sock";
  while (!stop_) {
    ++figures_.requests;
    auto reply = control::sendRequest(socket, {{"cmd", "status"}}, 2000);
    const bool answered = reply && reply->value("ok", false) && reply->contains("session") &&
                          (*reply)["session"].is_string() && (*reply)["session"] == "soak";
    if (answered) ++figures_.replies;
    else ++figures_.errors;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

void SoakSession::feed(pipeline::LoopOptions& options) {
  desk_.beginRun(1, options.behavior, {});
  desk_.feed(options, 1);
}

Result<SoakSessionFigures> SoakSession::finish() {
  stop_ = true;
  if (client_.joinable()) client_.join();
  desk_.endRun();
  auto stopped = json::parseJson(desk_.stop(), "stop-session");
  if (!stopped || stopped->value("ok", false) != true)
    return fail(ErrorCode::Internal, "bench soak: the session did not stop: " + (stopped ? stopped->dump() : stopped.error().message));
  figures_.summary = stopped->value("summary", std::string());
  std::ifstream file(figures_.summary);
  std::stringstream text;
  text << file.rdbuf();
  auto summary = json::parseJson(text.str(), figures_.summary);
  if (!summary) return std::unexpected(summary.error());
  figures_.sessionFrames = summary->value("frames", std::uint64_t{0});
  return figures_;
}

json::Json soakSessionJson(const SoakSessionFigures& f) {
  return {{"status_requests", f.requests}, {"status_replies", f.replies}, {"status_errors", f.errors},
          {"session_frames", f.sessionFrames}};
}

}  // namespace imp::bench
