// `imp ctl` (issue 28): the request table's checks on their own, then every request and
// every refusal against a real daemon on the simulated rig, as a shell would send them.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "runtime/control/control_client.hpp"
#include "runtime/control/control_server.hpp"
#include "runtime/control/requests.hpp"
#include "runtime/core/json.hpp"
#include "tests/daemon_process.hpp"
#include "tests/run_imp.hpp"

namespace {

namespace fs = std::filesystem;
using imp::control::buildRequest;
using imp::control::checkRequest;

TEST(ControlRequests, BuildsRequestsAndNamesTheFieldThatIsWrong) {
  auto answer = buildRequest("answer", {{"questionnaire", "q"}, {"item", "i"}, {"value", "3.5"}});
  ASSERT_TRUE(answer) << answer.error().message;
  EXPECT_EQ((*answer)["value"].get<double>(), 3.5);
  EXPECT_EQ((*answer)["cmd"], "answer");
  auto notNumber = buildRequest("answer", {{"questionnaire", "q"}, {"item", "i"}, {"value", "4x"}});
  ASSERT_FALSE(notNumber);
  EXPECT_NE(notNumber.error().message.find("\"value\""), std::string::npos) << notNumber.error().message;
  auto missing = buildRequest("answer", {{"questionnaire", "q"}, {"value", "4"}});
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("--item"), std::string::npos) << missing.error().message;
  EXPECT_FALSE(buildRequest("answer", {{"questionnaire", "q"}, {"item", "i"}, {"value", "nan"}}));
  EXPECT_FALSE(buildRequest("edit-mark", {{"mark", "-1"}, {"note", "n"}}));
  EXPECT_FALSE(buildRequest("nosuch", {}));
}

TEST(ControlRequests, ChecksWhatAPageSendsFieldByField) {
  using imp::json::Json;
  EXPECT_TRUE(checkRequest(Json{{"cmd", "mark"}, {"type", "slip"}, {"note", "x"}}));
  const auto message = [](const Json& j) {
    auto s = checkRequest(j);
    return s ? std::string("accepted") : s.error().message;
  };
  EXPECT_NE(message(Json::array()).find("object"), std::string::npos);
  EXPECT_NE(message(Json{{"note", "x"}}).find("\"cmd\""), std::string::npos);
  EXPECT_NE(message(Json{{"cmd", "launch"}}).find("\"cmd\""), std::string::npos);
  EXPECT_NE(message(Json{{"cmd", "mark"}, {"note", 3}}).find("\"note\""), std::string::npos);
  EXPECT_NE(message(Json{{"cmd", "mark"}, {"colour", "red"}}).find("\"colour\""), std::string::npos);
  EXPECT_NE(message(Json{{"cmd", "answer"}, {"questionnaire", "q"}, {"item", "i"}}).find("\"value\": missing"),
            std::string::npos);
  EXPECT_NE(message(Json{{"cmd", "edit-mark"}, {"mark", 1.5}, {"note", "n"}}).find("\"mark\""), std::string::npos);
}

TEST(ControlRequests, OnlyStatusAndMarksAreOpenToObservers) {
  for (const auto& r : imp::control::requests())
    EXPECT_EQ(r.drives, !(r.cmd == "status" || r.cmd == "mark" || r.cmd == "edit-mark")) << r.cmd;
}

TEST(ControlClient, AnOkReplyIsKeyValueLinesAndARefusalIsTheDaemonsReason) {
  using imp::json::Json;
  auto ok = imp::control::presentReply(Json{{"ok", true}, {"session", "A01"}, {"tasks", Json::array({1, 2})}}, false);
  EXPECT_EQ(ok.exitCode, 0);
  EXPECT_EQ(ok.out, "session: A01\ntasks: [1, 2]\n");
  auto refused = imp::control::presentReply(Json{{"ok", false}, {"error", "no session is running"}}, false);
  EXPECT_EQ(refused.exitCode, 1);
  EXPECT_EQ(refused.err, "no session is running\n");
  EXPECT_EQ(refused.out, "");
  auto asJson = imp::control::presentReply(Json{{"ok", false}, {"error", "x"}}, true);
  EXPECT_EQ(asJson.exitCode, 1);
  EXPECT_EQ(asJson.out, "{\"ok\": false, \"error\": \"x\"}\n");
}

// A raw client of a control socket: what a careless or hostile one does, byte by byte.
int connectTo(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size());
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0) << std::strerror(errno);
  return fd;
}

void sendText(int fd, const std::string& text) { ASSERT_EQ(::send(fd, text.data(), text.size(), MSG_NOSIGNAL), ssize_t(text.size())); }

// One reply line (without its newline), or what came before EOF or `timeoutMs`.
std::string readLine(int fd, int timeoutMs) {
  std::string line;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
  for (char c = 0; std::chrono::steady_clock::now() < until;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    if (::recv(fd, &c, 1, 0) != 1 || c == '\n') break;
    line += c;
  }
  return line;
}

// Issue 30, hostile pass 3, case 22: 16 clients that each sent `{"cmd":` and waited held
// every place, and every status after them got "too many control connections" for as long
// as they stayed. A newcomer now takes the longest-idle client's place (told why), and a
// request not whole within kRequestTimeoutMs is closed; a client idle after its answers is not.
TEST(ControlServerSocket, IdleAndHalfSentClientsNeverLockTheOperatorOut) {
  using imp::control::ControlServer;
  const std::string path = (fs::temp_directory_path() / ("imp_ctl_idle_" + std::to_string(::getpid()) + ".sock")).string();
  auto server = ControlServer::listenAt(path, [](const imp::json::Json&) { return imp::control::okReply({{"state", "running"}}); });
  ASSERT_TRUE(server) << server.error().message;
  std::vector<int> idle;
  for (std::size_t i = 0; i < ControlServer::kMaxClients; ++i) {
    idle.push_back(connectTo(path));
    sendText(idle.back(), "{\"cmd\":");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // idle[0] is the longest idle
  }
  const int op = connectTo(path);
  sendText(op, "{\"cmd\": \"status\"}\n");
  EXPECT_EQ(readLine(op, 2000), "{\"ok\": true, \"state\": \"running\"}");
  EXPECT_EQ(readLine(idle[0], 2000),
            "{\"ok\": false, \"error\": \"closing the longest-idle of 16 control connections, to let a new one in\"}");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(readLine(idle[1], ControlServer::kRequestTimeoutMs + 2000),
            "{\"ok\": false, \"error\": \"no whole request within 5 s (one JSON object a line); closing\"}");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(ControlServer::kRequestTimeoutMs + 1000));
  sendText(op, "{\"cmd\": \"status\"}\n");
  EXPECT_EQ(readLine(op, 2000), "{\"ok\": true, \"state\": \"running\"}") << "idle after its answers, it stays";
  for (int fd : idle) ::close(fd);
  ::close(op);
}

class CtlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("imp_ctl_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    daemon_.emplace(dir_);
  }
  void TearDown() override {
    daemon_.reset();
    fs::remove_all(dir_);
  }
  imp::test::SplitOutcome ctl(const std::string& args) {
    return imp::test::runImpSplit("ctl --socket " + daemon_->socket() + " " + args);
  }
  // A refusal: exit 1, nothing on stdout, the daemon's reason on stderr.
  void expectRefused(const std::string& args, const std::string& reason) {
    auto r = ctl(args);
    EXPECT_EQ(r.exitCode, 1) << args << ": " << r.stdoutText << r.stderrText;
    EXPECT_EQ(r.stdoutText, "") << args;
    EXPECT_NE(r.stderrText.find(reason), std::string::npos) << args << ": " << r.stderrText;
  }
  void expectOk(const std::string& args, const std::string& shown) {
    auto r = ctl(args);
    EXPECT_EQ(r.exitCode, 0) << args << ": " << r.stdoutText << r.stderrText << daemon_->log();
    EXPECT_NE(r.stdoutText.find(shown), std::string::npos) << args << ": " << r.stdoutText;
  }

  fs::path dir_;
  std::optional<imp::test::DaemonProcess> daemon_;
};

TEST_F(CtlTest, EveryRequestAndEveryRefusalFromAShell) {
  ASSERT_TRUE(daemon_->start()) << daemon_->log();
  // Bad arguments never reach the daemon: exit 2.
  EXPECT_EQ(ctl("").exitCode, 2);
  EXPECT_EQ(ctl("launch").exitCode, 2);
  EXPECT_EQ(ctl("start-session --group A").exitCode, 2) << "--participant is required";
  EXPECT_EQ(ctl("answer --questionnaire satisfaction --item easiness --value lots").exitCode, 2);
  EXPECT_EQ(ctl("mark --colour red").exitCode, 2);

  expectOk("status", "state: running");
  auto json = ctl("status --json");
  ASSERT_EQ(json.exitCode, 0);
  auto parsed = imp::json::parseJson(json.stdoutText, "status");
  ASSERT_TRUE(parsed) << json.stdoutText;
  EXPECT_EQ((*parsed)["ok"], true);
  EXPECT_EQ((*parsed)["state"], "running");

  // Nothing runs yet.
  for (const char* cmd : {"next-task", "abort-task", "mark --note x"}) expectRefused(cmd, "no study session is running");
  expectRefused("answer --questionnaire satisfaction --item easiness --value 4", "no study session is running");
  expectRefused("stop-session", "no session is running");
  // Refusals of start-session, as the daemon words them.
  expectRefused("start-session --participant A01 --group Z", "not one of the study's");
  expectRefused("start-session --participant ../A01 --group A", "1 to 64 bytes");
  expectRefused("start-session --participant A01 --group A --study /etc/passwd", "outside the folders allowed");
  expectRefused("load-prototype --path /etc/passwd", "outside the folders allowed");

  expectOk("start-session --participant A01 --group A", "session: A01");
  expectRefused("start-session --participant A02 --group A", "is running; stop it first");
  expectRefused("reload", "stop it first");
  expectRefused("load-prototype --path " + std::string(IMP_TEST_CONFIG_DIR) + "/prototypes/oven.yaml", "stop it first");
  expectRefused("abort-task", "abort-task: no task is running");
  expectOk("next-task", "queued: next-task");
  expectOk("mark --note \"looks for the start button\"", "queued: mark");
  expectOk("abort-task", "queued: abort-task");
  expectRefused("abort-task", "abort-task: no task is running");  // the queued abort counts
  expectRefused("mark --type frown --note x", "no marker type 'frown'");
  auto typed = ctl("mark --type slip --note \"meant grill\" --json");
  ASSERT_EQ(typed.exitCode, 0) << typed.stderrText;
  auto mark = imp::json::parseJson(typed.stdoutText, "mark");
  ASSERT_TRUE(mark && mark->contains("mark")) << typed.stdoutText;
  const std::string number = std::to_string((*mark)["mark"].get<int>());
  expectOk("edit-mark --mark " + number + " --note \"meant the grill button\"", "queued: edit-mark");
  expectRefused("edit-mark --mark 99 --note x", "no mark 99");
  expectRefused("answer --questionnaire satisfaction --item easiness --value 99", "satisfaction");
  expectRefused("answer --questionnaire nosuch --item easiness --value 3", "nosuch");
  expectOk("answer --questionnaire satisfaction --item easiness --value 4", "queued: answer");
  expectOk("stop-session", "summary: ");
  {
    std::ifstream in(fs::path(daemon_->out()) / "studies" / "oven-usability" / "sessions" / "A01" / "timeline.jsonl");
    bool typedMark = false, correction = false;
    for (std::string line; std::getline(in, line);) {
      auto j = imp::json::parseJson(line, "timeline");
      ASSERT_TRUE(j) << line;
      typedMark |= (*j)["kind"] == "mark" && j->value("type", "") == "slip" && j->value("label", "") == "Slip" &&
                   j->value("note", "") == "meant grill";
      correction |= (*j)["kind"] == "mark_note" && std::to_string(j->value("mark", -1)) == number;
    }
    EXPECT_TRUE(typedMark) << "the typed mark on the timeline, its note as first written";
    EXPECT_TRUE(correction) << "the correction names the mark";
  }
  // A participant has one session: a second start is refused with the reason.
  expectRefused("start-session --participant A01 --group A", "already has a session");

  expectOk("reload", "reloading: true");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(daemon_->waitRunning()) << daemon_->log();
  expectOk("shutdown", "stopping: true");
  EXPECT_EQ(daemon_->wait(10), 0) << daemon_->log();
  // No daemon: a refusal that says where it looked.
  expectRefused("status", "cannot reach the daemon");
}

TEST(CtlCli, WithoutSocketOrRuntimeDirItSaysToPassOne) {
  auto r = imp::test::runImpSplit("ctl status");  // XDG_RUNTIME_DIR as the test runs it
  if (std::getenv("XDG_RUNTIME_DIR") == nullptr && geteuid() != 0) {
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.stderrText.find("--socket"), std::string::npos) << r.stderrText;
  } else {
    EXPECT_EQ(r.exitCode, 1) << "no daemon on the default socket: " << r.stderrText;
    EXPECT_NE(r.stderrText.find("control.sock"), std::string::npos) << r.stderrText;
  }
}

}  // namespace
