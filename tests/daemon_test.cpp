// `imp daemon` under a stand-in service manager: a datagram socket as NOTIFY_SOCKET,
// the control socket driven like a client would, then SIGTERM.
#include <gtest/gtest.h>

#include <cstdlib>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>
#include <vector>

#include "hal/clock.hpp"
#include "runtime/core/json.hpp"
#include "tests/run_imp.hpp"
#include "tests/time_scale.hpp"
#include "tests/yaml_bomb.hpp"

namespace {

using imp::test::timeScale;

std::chrono::milliseconds scaled(std::chrono::milliseconds ms) {
  return std::chrono::milliseconds(static_cast<long long>(static_cast<double>(ms.count()) * timeScale()));
}

namespace fs = std::filesystem;

int unixSocket(int type, const std::string& path, bool bindIt) {
  const int fd = socket(AF_UNIX, type | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  const int r = bindIt ? bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr)
                       : connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  if (r != 0) {
    close(fd);
    return -1;
  }
  timeval tv{0, 200'000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return fd;
}

// How the daemon is started: with --socket (the default), socket-activated (a listening
// socket passed as descriptor 3, as systemd does), with or without XDG_RUNTIME_DIR (unset
// when empty), and as user nobody when the test runs as root.
struct Launch {
  std::string config;  // empty: config/sim/hot-mixer.yaml
  bool socketOption = true;
  int activatedFd = -1;
  std::string xdgRuntimeDir;
  bool notRoot = false;
};

class DaemonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("imp_daemon_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    notify_ = unixSocket(SOCK_DGRAM, (dir_ / "notify").string(), true);
    ASSERT_GE(notify_, 0);
  }
  void TearDown() override {
    if (child_ > 0) kill(child_, SIGKILL), waitpid(child_, nullptr, 0);
    close(notify_);
    fs::remove_all(dir_);
  }

  void start(const Launch& how = {}) {
    child_ = fork();
    if (child_ == 0) {
      setenv("NOTIFY_SOCKET", (dir_ / "notify").c_str(), 1);
      setenv("WATCHDOG_USEC", "400000", 1);
      if (how.xdgRuntimeDir.empty())
        unsetenv("XDG_RUNTIME_DIR");
      else
        setenv("XDG_RUNTIME_DIR", how.xdgRuntimeDir.c_str(), 1);
      if (how.activatedFd >= 0) {
        if (how.activatedFd == 3 ? fcntl(3, F_SETFD, 0) != 0 : dup2(how.activatedFd, 3) != 3) _exit(126);
        setenv("LISTEN_FDS", "1", 1);
        setenv("LISTEN_PID", std::to_string(getpid()).c_str(), 1);
      }
      const std::string imp = std::string(IMP_BINARY_DIR) + "/runtime/app/imp";
      const std::string config = how.config.empty() ? std::string(IMP_TEST_CONFIG_DIR) + "/sim/hot-mixer.yaml" : how.config;
      const std::string out = (dir_ / "out").string(), ctl = (dir_ / "ctl.sock").string();
      const std::string log = (dir_ / "daemon.log").string();
      freopen(log.c_str(), "w", stderr);
      if (how.notRoot && geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(125);
      std::vector<const char*> argv{imp.c_str(), "daemon", "--config", config.c_str(), "--out", out.c_str()};
      if (how.socketOption) argv.insert(argv.end(), {"--socket", ctl.c_str()});
      argv.push_back(nullptr);
      execv(imp.c_str(), const_cast<char* const*>(argv.data()));
      _exit(127);
    }
  }

  // SIGTERM, then the exit status (-1 when it did not stop within `seconds`).
  int stop(double seconds = 2.0) {
    if (kill(child_, SIGTERM) != 0) return -1;
    seconds *= timeScale();
    const auto t0 = imp::monotonicNowNs();
    int status = 0;
    pid_t done = 0;
    while (done == 0 && imp::monotonicNowNs() - t0 < imp::secondsToNs(seconds)) {
      done = waitpid(child_, &status, WNOHANG);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (done != child_) return -1;
    child_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::string daemonLog() const {
    std::ifstream in(dir_ / "daemon.log");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  // Reads the notifications waiting, as systemd does: unread, ten of them fill the socket's
  // queue and the daemon's next sd_notify blocks.
  void drainNotify() {
    char buf[512];
    for (ssize_t n; (n = recv(notify_, buf, sizeof buf, MSG_DONTWAIT)) > 0;) seen_ += std::string(buf, static_cast<std::size_t>(n)) + "\n";
  }

  // Waits for a notification containing `what`; everything received is kept in seen_.
  bool waitNotify(const std::string& what, double seconds) {
    const auto deadline = imp::monotonicNowNs() + imp::secondsToNs(seconds);
    char buf[512];
    while (imp::monotonicNowNs() < deadline) {
      const ssize_t n = recv(notify_, buf, sizeof buf, 0);
      if (n <= 0) continue;
      const std::string msg(buf, static_cast<std::size_t>(n));
      seen_ += msg + "\n";
      if (msg.find(what) != std::string::npos) return true;
    }
    return false;
  }

  std::string request(int fd, const std::string& line) {
    const std::string out = line + "\n";
    EXPECT_EQ(send(fd, out.data(), out.size(), MSG_NOSIGNAL), static_cast<ssize_t>(out.size()));
    std::string reply;
    char c;
    const auto deadline = imp::monotonicNowNs() + imp::secondsToNs(5 * timeScale());
    while (imp::monotonicNowNs() < deadline) {
      drainNotify();
      const ssize_t n = recv(fd, &c, 1, 0);
      if (n == 1 && c == '\n') break;
      if (n == 1) reply += c;
    }
    return reply;
  }

  fs::path dir_;
  int notify_ = -1;
  pid_t child_ = -1;
  std::string seen_;
};

TEST_F(DaemonTest, NotifiesServesTheControlSocketReloadsAndStopsOnSigterm) {
  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  ASSERT_TRUE(waitNotify("WATCHDOG=1", 10)) << seen_;
  EXPECT_NE(seen_.find("STATUS=running"), std::string::npos) << seen_;

  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(ctl, 0);
  EXPECT_EQ(fs::status(dir_ / "ctl.sock").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::group_write);
  const std::string status = request(ctl, R"({"cmd": "status"})");
  EXPECT_NE(status.find("\"ok\": true"), std::string::npos) << status;
  EXPECT_NE(status.find("\"state\": \"running\""), std::string::npos) << status;
  EXPECT_NE(request(ctl, "{not json").find("malformed request: byte 2: syntax error"), std::string::npos);
  EXPECT_NE(request(ctl, R"({"cmd": "dance"})").find("unknown command 'dance'"), std::string::npos);
  // Issue 30, second pass: a mistyped field was taken (the note lost), and a request after a
  // NUL was dropped unread; both are refused naming what is wrong.
  const std::string typo = request(ctl, R"({"cmd": "mark", "notes": "pressed grill twice"})");
  EXPECT_NE(typo.find(R"(\"notes\": not a field of this request)"), std::string::npos) << typo;
  EXPECT_NE(request(ctl, std::string("{\"cmd\": \"status\"}\0{\"cmd\": \"shutdown\"}", 37)).find("a NUL byte"),
            std::string::npos);
  {  // a line over the limit that ends within the read taking it past: refused, the client closed
    const int big = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
    ASSERT_GE(big, 0);
    const std::string longLine = R"({"cmd": "mark", "note": ")" + std::string(5000, 'x') + R"("})";
    EXPECT_NE(request(big, longLine).find("request longer than 4096 bytes"), std::string::npos);
    close(big);
  }
  EXPECT_NE(request(ctl, R"({"cmd": "start-session", "name": "p01"})").find("\"ok\": true"), std::string::npos);
  EXPECT_NE(request(ctl, R"({"cmd": "start-session", "name": "p02"})").find("is running"), std::string::npos);
  std::this_thread::sleep_for(scaled(std::chrono::milliseconds(300)));
  EXPECT_NE(request(ctl, R"({"cmd": "stop-session"})").find("p01.json"), std::string::npos);
  std::ifstream summaryFile(dir_ / "out" / "sessions" / "p01.json");
  auto summary = imp::json::parseJson(std::string(std::istreambuf_iterator<char>(summaryFile), {}), "p01.json");
  ASSERT_TRUE(summary) << summary.error().message;
  EXPECT_EQ(imp::json::getString(*summary, "session"), "p01");
  EXPECT_GT((*summary)["frames"].get<int>(), 0) << summary->dump();
  EXPECT_GT((*summary)["duration_s"].get<double>(), 0.2) << summary->dump();
  EXPECT_NE(request(ctl, R"({"cmd": "load-prototype", "path": "/nonexistent.yaml"})").find("\"ok\": false"),
            std::string::npos);

  seen_.clear();
  EXPECT_NE(request(ctl, R"({"cmd": "reload"})").find("\"reloading\": true"), std::string::npos);
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  EXPECT_NE(seen_.find("RELOADING=1"), std::string::npos) << seen_;
  close(ctl);

  ASSERT_EQ(stop(), 0) << "the daemon did not stop cleanly within 2 s of SIGTERM";
  EXPECT_TRUE(waitNotify("STOPPING=1", 1)) << seen_;
  EXPECT_FALSE(fs::exists(dir_ / "ctl.sock"));  // removed on the way out
  std::ifstream log(dir_ / "daemon.log");
  std::string first;
  std::getline(log, first);
  EXPECT_EQ(first.rfind("<6>", 0), 0u) << first;  // journald priority prefix
}

// SIGHUP reloads as the control socket's reload does, and a valid load-prototype swaps
// the prototype in with a reload (the service manager hears RELOADING=1, then READY=1).
TEST_F(DaemonTest, ReloadsOnSighupAndLoadsAValidPrototype) {
  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  seen_.clear();
  ASSERT_EQ(kill(child_, SIGHUP), 0);
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  EXPECT_NE(seen_.find("RELOADING=1"), std::string::npos) << seen_;
  EXPECT_NE(seen_.find("STATUS=running (reloaded)"), std::string::npos) << seen_;

  const fs::path prototype = dir_ / "out" / "mixer-copy.yaml";  // --out: an allowed root
  fs::create_directories(prototype.parent_path());
  fs::copy_file(std::string(IMP_TEST_CONFIG_DIR) + "/prototypes/hot-mixer.yaml", prototype);
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(ctl, 0);
  seen_.clear();
  const std::string loaded = request(ctl, R"({"cmd": "load-prototype", "path": ")" + prototype.string() + "\"}");
  EXPECT_NE(loaded.find("\"ok\": true"), std::string::npos) << loaded;
  EXPECT_NE(loaded.find("\"reloading\": true"), std::string::npos) << loaded;
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_ << daemonLog();
  const std::string status = request(ctl, R"({"cmd": "status"})");
  EXPECT_NE(status.find("\"state\": \"running\""), std::string::npos) << status << daemonLog();
  close(ctl);
  EXPECT_EQ(stop(), 0);
}

TEST_F(DaemonTest, ServesASocketPassedBySocketActivation) {
  const fs::path activated = dir_ / "activated.sock";
  const int listening = unixSocket(SOCK_STREAM, activated.string(), true);
  ASSERT_GE(listening, 0);
  ASSERT_EQ(listen(listening, 8), 0);
  start({.socketOption = false, .activatedFd = listening, .xdgRuntimeDir = (dir_ / "xdg").string()});
  close(listening);
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_ << daemonLog();
  const int ctl = unixSocket(SOCK_STREAM, activated.string(), false);
  ASSERT_GE(ctl, 0);
  const std::string status = request(ctl, R"({"cmd": "status"})");
  EXPECT_NE(status.find("\"ok\": true"), std::string::npos) << status;
  close(ctl);
  EXPECT_EQ(stop(), 0);
  EXPECT_FALSE(fs::exists(dir_ / "xdg" / "imp")) << "socket-activated: no socket of its own";
  EXPECT_TRUE(fs::exists(activated)) << "the socket file is the service manager's to remove";
  EXPECT_NE(daemonLog().find("control socket from systemd"), std::string::npos) << daemonLog();
}

// Typed by hand outside systemd: no --socket, the socket goes into the user's runtime
// directory, in an `imp` folder only that user can enter.
TEST_F(DaemonTest, WithoutSocketOptionListensInXdgRuntimeDir) {
  const fs::path xdg = dir_ / "xdg";
  fs::create_directories(xdg);
  start({.socketOption = false, .xdgRuntimeDir = xdg.string()});
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_ << daemonLog();
  const fs::path sock = xdg / "imp" / "control.sock";
  EXPECT_EQ(fs::status(xdg / "imp").permissions() & fs::perms::all, fs::perms::owner_all);
  const int ctl = unixSocket(SOCK_STREAM, sock.string(), false);
  ASSERT_GE(ctl, 0) << daemonLog();
  const std::string status = request(ctl, R"({"cmd": "status"})");
  EXPECT_NE(status.find("\"ok\": true"), std::string::npos) << status;
  close(ctl);
  EXPECT_NE(daemonLog().find("control socket " + sock.string()), std::string::npos) << daemonLog();
  EXPECT_EQ(stop(), 0);
  EXPECT_FALSE(fs::exists(sock));
}

TEST_F(DaemonTest, WithoutSocketOptionOrXdgRuntimeDirANonRootUserIsToldToPassOne) {
  start({.socketOption = false, .notRoot = true});
  int status = 0;
  const auto t0 = imp::monotonicNowNs();
  while (waitpid(child_, &status, WNOHANG) == 0 && imp::monotonicNowNs() - t0 < imp::secondsToNs(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(WIFEXITED(status)) << daemonLog();
  child_ = -1;
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(daemonLog().find("XDG_RUNTIME_DIR is not set and this is not root; pass --socket PATH"), std::string::npos)
      << daemonLog();
}

// Issue 17's daemon defects, each once.
TEST_F(DaemonTest, AClientThatNeverReadsIsDroppedAndBlocksNobody) {
  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  const int greedy = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(greedy, 0);
  const std::string line = "{\"cmd\": \"status\"}\n";
  std::string burst;
  for (int i = 0; i < 2000; ++i) burst += line;
  (void)send(greedy, burst.data(), burst.size(), MSG_NOSIGNAL | MSG_DONTWAIT);  // and never read
  const int polite = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(polite, 0);
  const auto t0 = imp::monotonicNowNs();
  EXPECT_NE(request(polite, R"({"cmd": "status"})").find("\"ok\": true"), std::string::npos);
  EXPECT_LT(imp::nsToSeconds(imp::monotonicNowNs() - t0), 2.0) << "another client's replies held this one up";
  close(polite);
  // Its replies fill its socket buffer, then its pending output: it is dropped.
  for (int i = 0; i < 100 && daemonLog().find("dropping a client") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_NE(daemonLog().find("dropping a client"), std::string::npos) << daemonLog();
  EXPECT_EQ(stop(), 0) << "SIGTERM must stop the daemon within 2 s whatever a client does";
  close(greedy);
}

TEST_F(DaemonTest, ASocketPathThatIsAFileIsLeftAloneAndASecondDaemonIsRefused) {
  const fs::path file = dir_ / "notes.txt";
  std::ofstream(file) << "precious\n";
  const std::string config = std::string(IMP_TEST_CONFIG_DIR) + "/sim/hot-mixer.yaml";
  auto onFile = imp::test::runImp("daemon --config " + config + " --socket " + file.string() + " --out " +
                                  (dir_ / "o1").string());
  EXPECT_EQ(onFile.exitCode, 2) << onFile.output;
  EXPECT_NE(onFile.output.find("exists and is not a socket"), std::string::npos) << onFile.output;
  std::ifstream in(file);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "precious\n");

  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  auto second = imp::test::runImp("daemon --config " + config + " --socket " + (dir_ / "ctl.sock").string() +
                                  " --out " + (dir_ / "o2").string());
  EXPECT_EQ(second.exitCode, 1) << second.output;
  EXPECT_NE(second.output.find("another imp daemon serves this socket"), std::string::npos) << second.output;
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  EXPECT_NE(request(ctl, R"({"cmd": "status"})").find("\"ok\": true"), std::string::npos) << "the first still serves";
  close(ctl);
  EXPECT_EQ(stop(), 0);
}

TEST_F(DaemonTest, SessionsSurviveReloadsAndSigtermAndRefuseBadNames) {
  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(ctl, 0);
  EXPECT_NE(request(ctl, R"({"cmd": "start-session", "name": ")" + std::string(300, 'x') + "\"}").find("64 bytes"),
            std::string::npos);
  EXPECT_NE(request(ctl, R"({"cmd": "start-session", "name": "../etc"})").find("\"ok\": false"), std::string::npos);
  // Python's json.dumps writes "J\u00fcrgen": the escape is read, the name kept.
  EXPECT_NE(request(ctl, R"({"cmd": "start-session", "name": "J\u00fcrgen"})").find("\"ok\": true"), std::string::npos);
  std::this_thread::sleep_for(scaled(std::chrono::milliseconds(300)));
  seen_.clear();
  ASSERT_EQ(kill(child_, SIGHUP), 0);  // the pipeline restarts with its counts from zero
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  std::this_thread::sleep_for(scaled(std::chrono::milliseconds(300)));
  close(ctl);
  EXPECT_EQ(stop(), 0);  // a session still running is ended and written
  std::ifstream file(dir_ / "out" / "sessions" / "Jürgen.json");
  auto summary = imp::json::parseJson(std::string(std::istreambuf_iterator<char>(file), {}), "session");
  ASSERT_TRUE(summary) << summary.error().message;
  const auto frames = (*summary)["frames"].get<std::uint64_t>();
  EXPECT_GT(frames, 0u);
  EXPECT_LT(frames, 100000u) << "a counter wrapped across the reload";
  EXPECT_EQ(imp::json::getString(*summary, "ended"), "the daemon stopped");
  EXPECT_TRUE(fs::exists(dir_ / "out" / "run-1")) << "each pipeline run writes into its own folder";
  EXPECT_TRUE(fs::exists(dir_ / "out" / "run-2"));
}

// Issue 30: a second start-session p1 / stop-session wrote over out/sessions/p1.json. The
// participant's second session is refused with the reason, and the first file is kept.
TEST_F(DaemonTest, AParticipantsSecondSessionIsRefusedAndTheFirstKept) {
  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(ctl, 0);
  ASSERT_NE(request(ctl, R"({"cmd": "start-session", "name": "p1"})").find("\"ok\": true"), std::string::npos);
  ASSERT_NE(request(ctl, R"({"cmd": "stop-session"})").find("\"ok\": true"), std::string::npos);
  const fs::path kept = dir_ / "out" / "sessions" / "p1.json";
  std::ifstream in(kept);
  const std::string first(std::istreambuf_iterator<char>(in), {});
  ASSERT_FALSE(first.empty());
  const std::string again = request(ctl, R"({"cmd": "start-session", "name": "p1"})");
  EXPECT_NE(again.find("\"ok\": false"), std::string::npos) << again;
  EXPECT_NE(again.find("participant 'p1' already has a session in " + kept.string()), std::string::npos) << again;
  EXPECT_NE(request(ctl, R"({"cmd": "stop-session"})").find("no session is running"), std::string::npos);
  std::ifstream after(kept);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(after), {}), first);
  close(ctl);
  EXPECT_EQ(stop(), 0);
}

TEST_F(DaemonTest, AnInvalidPrototypeIsRefusedAndThePipelineGoesOn) {
  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  std::ifstream in(std::string(IMP_TEST_CONFIG_DIR) + "/prototypes/hot-mixer.yaml");
  std::string text(std::istreambuf_iterator<char>(in), {});
  const auto at = text.find("size: [0.022, 0.022]");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 20, "size: [0, 0]");
  const fs::path out = fs::canonical(dir_) / "out";
  std::ofstream(out / "bad.yaml") << text;
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  const std::string bad = request(ctl, R"({"cmd": "load-prototype", "path": ")" + (out / "bad.yaml").string() + "\"}");
  EXPECT_NE(bad.find("\"ok\": false"), std::string::npos) << bad;
  EXPECT_NE(bad.find((out / "bad.yaml").string() + ":"), std::string::npos) << "the file and line: " << bad;
  EXPECT_NE(bad.find("not a valid prototype file"), std::string::npos) << bad;
  EXPECT_NE(daemonLog().find("sizes must be > 0"), std::string::npos) << "the whole error is in the log";
  const std::string dir = request(ctl, R"({"cmd": "load-prototype", "path": ")" + out.string() + "\"}");
  EXPECT_NE(dir.find("not a regular file"), std::string::npos) << dir;
  std::this_thread::sleep_for(scaled(std::chrono::milliseconds(300)));
  const std::string status = request(ctl, R"({"cmd": "status"})");
  EXPECT_NE(status.find("\"state\": \"running\""), std::string::npos) << status;
  close(ctl);
  EXPECT_EQ(stop(), 0);
}

// Issue 30, hostile pass 3, case 30: `reload` of a run config that does not load (an alias
// bomb, a careless edit) replied ok, tore the running pipeline down and left the station in
// state error, still showing the last run's fps. The config is now checked as a run checks
// it before the pipeline is given up: a broken one is refused (over the socket and on
// SIGHUP) and the pipeline runs on; a station in error shows no frame rate.
TEST_F(DaemonTest, AReloadOfABrokenConfigIsRefusedAndTheStationRunsOn) {
  const std::string cfg = IMP_TEST_CONFIG_DIR;
  const std::string parts = "board: !include " + cfg + "/boards/hot-mixer-desk.yaml\nprototype: !include " + cfg +
                            "/prototypes/hot-mixer.yaml\nscenario: !include " + cfg + "/sim/scenarios/hot-mixer-press.yaml\n";
  const fs::path config = dir_ / "run.yaml";
  std::ofstream(config) << "rig: !include " << cfg << "/sim/rig.yaml\n" << parts << "render: {enabled: false}\n";
  Launch how;
  how.config = config.string();
  start(how);
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  std::ofstream(config) << imp::test::yamlAliasBomb(8) << "rig: !include " << cfg << "/sim/rig.yaml\n" << parts
                        << "render: {enabled: false, bomb: *a8}\n";
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  const std::string refused = request(ctl, R"({"cmd": "reload"})");
  EXPECT_NE(refused.find("\"ok\": false"), std::string::npos) << refused;
  EXPECT_NE(refused.find(config.string() + ": not a valid run config; the running pipeline goes on"), std::string::npos)
      << refused;
  kill(child_, SIGHUP);
  std::this_thread::sleep_for(scaled(std::chrono::milliseconds(500)));
  const auto status = imp::json::parseJson(request(ctl, R"({"cmd": "status"})"), "status");
  ASSERT_TRUE(status);
  EXPECT_EQ((*status)["state"], "running") << status->dump();
  EXPECT_EQ((*status)["run"], 1) << "neither reload gave the pipeline up";
  EXPECT_GT((*status)["fps"].get<double>(), 0);
  EXPECT_NE(daemonLog().find("alias bomb"), std::string::npos) << "the whole error is in the log";
  // A config that passes but whose camera does not open: the station is in error, no fps.
  std::ofstream(config) << "rig: {devices: {camera: {backend: replay, dir: " << (dir_ / "none").string()
                        << "}, switch: {backend: \"null\"}, encoder: {backend: \"null\"}, display: {backend: \"null\"}}}\n"
                        << parts << "render: {enabled: false}\n";
  EXPECT_NE(request(ctl, R"({"cmd": "reload"})").find("\"ok\": true"), std::string::npos);
  std::string state;
  for (int i = 0; i < 50 && state != "error"; ++i) {
    std::this_thread::sleep_for(scaled(std::chrono::milliseconds(100)));
    const auto s = imp::json::parseJson(request(ctl, R"({"cmd": "status"})"), "status");
    ASSERT_TRUE(s);
    state = (*s)["state"].get<std::string>();
    if (state == "error") {
      EXPECT_EQ((*s)["fps"], 0) << s->dump();
    }
  }
  EXPECT_EQ(state, "error");
  close(ctl);
  EXPECT_EQ(stop(), 0);
}

// Issue 30 over the socket: a file outside the allowed roots (the config's folder and --out)
// is refused, also through a symlink inside them; one inside that does not parse is told by
// file and line, never by its text; duplicate keys are refused naming the key (the last
// "cmd" used to win: a shutdown); a study nested 20 000 '(' deep is an error, not a crash.
TEST_F(DaemonTest, SocketPathsAreConfinedAndErrorsNeverQuoteTheFile) {
  start();
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;
  const fs::path out = fs::canonical(dir_) / "out";
  const std::string secretLine = "root:$6$s3cr3tSalt$hash:19000:0:99999:7:::";
  std::ofstream(dir_ / "shadow") << secretLine << "\n";
  std::ofstream(out / "shadow") << secretLine << "\n";
  fs::create_symlink(dir_ / "shadow", out / "link.yaml");
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(ctl, 0);
  auto ask = [&](const std::string& cmd, const std::string& key, const fs::path& path) {
    const std::string who = cmd == "start-session" ? R"(, "name": "p1", "group": "A")" : "";
    return request(ctl, R"({"cmd": ")" + cmd + R"(", ")" + key + R"(": ")" + path.string() + "\"" + who + "}");
  };
  for (const fs::path& outside : {dir_ / "shadow", out / "link.yaml", out / ".." / "shadow"}) {
    const std::string r = ask("load-prototype", "path", outside);
    EXPECT_NE(r.find("outside the folders allowed"), std::string::npos) << r;
    EXPECT_NE(ask("start-session", "study", outside).find("outside the folders allowed"), std::string::npos);
  }
  for (const std::string& r : {ask("load-prototype", "path", out / "shadow"), ask("start-session", "study", out / "shadow")}) {
    EXPECT_NE(r.find("\"ok\": false"), std::string::npos) << r;
    EXPECT_NE(r.find((out / "shadow").string()), std::string::npos) << r;
    EXPECT_EQ(r.find("s3cr3t"), std::string::npos) << "the file's text came back: " << r;
    EXPECT_EQ(r.find("root"), std::string::npos) << r;
  }
  EXPECT_NE(request(ctl, R"({"cmd":"status","cmd":"shutdown"})").find(R"(duplicate key \"cmd\")"), std::string::npos);
  std::ifstream in(std::string(IMP_TEST_CONFIG_DIR) + "/studies/oven-usability.yaml");
  std::string study(std::istreambuf_iterator<char>(in), {});
  const auto at = study.find("success: '");
  ASSERT_NE(at, std::string::npos);
  study.insert(at + 10, std::string(20000, '(') + "mode == 1" + std::string(20000, ')') + " or ");
  std::ofstream(out / "deep.yaml") << study;
  const std::string deep = ask("start-session", "study", out / "deep.yaml");
  EXPECT_NE(deep.find("\"ok\": false"), std::string::npos) << deep;
  EXPECT_NE(daemonLog().find("nested deeper than"), std::string::npos) << daemonLog();
  const std::string status = request(ctl, R"({"cmd": "status"})");
  EXPECT_NE(status.find("\"state\": \"running\""), std::string::npos) << "still serving: " << status;
  close(ctl);
  EXPECT_EQ(stop(), 0);
}

// A study session through the control socket (issue 16): start-session with a study and a
// group, the operator's next-task, mark, answer and stop-session, all on the timeline; a
// re-exported FMU is picked up at the next session start (a reload first), never mid-session.
TEST_F(DaemonTest, StudySessionsRunTheirTasksAndPickUpAReexportedModelBetweenParticipants) {
  const std::string cfg = IMP_TEST_CONFIG_DIR;
  fs::copy_file(std::string(IMP_BINARY_DIR) + "/fmus/oven.fmu", dir_ / "oven.fmu");
  std::ifstream proto(cfg + "/prototypes/oven.yaml");
  std::ofstream(dir_ / "oven.yaml") << std::string(std::istreambuf_iterator<char>(proto), {});  // its FMU beside it
  std::ofstream(dir_ / "run.yaml") << "rig: !include " << cfg << "/sim/rig-study.yaml\n"
                                   << "board: !include " << cfg << "/boards/hot-mixer-desk.yaml\n"
                                   << "prototype: !include " << (dir_ / "oven.yaml").string() << "\n"
                                   << "scenario: !include " << cfg << "/sim/scenarios/oven-demo.yaml\nrender: {enabled: false}\n"
                                   << "session: {study: " << cfg << "/studies/oven-usability.yaml}\n";
  start({.config = (dir_ / "run.yaml").string()});
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_ << daemonLog();
  const int ctl = unixSocket(SOCK_STREAM, (dir_ / "ctl.sock").string(), false);
  ASSERT_GE(ctl, 0);
  const std::string noGroup = request(ctl, R"({"cmd": "start-session", "name": "A01"})");
  EXPECT_NE(noGroup.find("with a study needs"), std::string::npos) << noGroup;
  EXPECT_NE(request(ctl, R"({"cmd": "start-session", "name": "A01", "group": "Z"})").find("not one of the study's"),
            std::string::npos);
  const std::string started = request(ctl, R"({"cmd": "start-session", "name": "A01", "group": "A"})");
  ASSERT_NE(started.find("\"ok\": true"), std::string::npos) << started;
  EXPECT_NE(started.find("\"model_reloaded\": false"), std::string::npos) << started;
  EXPECT_NE(request(ctl, R"({"cmd": "reload"})").find("stop it first"), std::string::npos);
  EXPECT_NE(request(ctl, R"({"cmd": "next-task"})").find("\"ok\": true"), std::string::npos);
  EXPECT_NE(request(ctl, R"({"cmd": "mark", "note": "looks for the start button"})").find("\"ok\": true"), std::string::npos);
  EXPECT_NE(request(ctl, R"({"cmd": "answer", "questionnaire": "satisfaction", "item": "easiness"})")
                .find(R"(answer: \"value\": missing)"),
            std::string::npos);
  // Issue 30: checked against the study before "queued" - the scale, the ids.
  for (const char* bad : {R"("questionnaire": "satisfaction", "item": "easiness", "value": 99)",
                          R"("questionnaire": "satisfaction", "item": "easiness", "value": -1e308)",
                          R"("questionnaire": "nosuch", "item": "easiness", "value": 3)",
                          R"("questionnaire": "satisfaction", "item": "nosuch", "value": 3)"}) {
    const std::string r = request(ctl, std::string(R"({"cmd": "answer", )") + bad + "}");
    EXPECT_NE(r.find("\"ok\": false"), std::string::npos) << bad << ": " << r;
  }
  EXPECT_NE(request(ctl, R"({"cmd": "answer", "questionnaire": "satisfaction", "item": "easiness", "value": 4})")
                .find("\"queued\""),
            std::string::npos);
  std::this_thread::sleep_for(scaled(std::chrono::milliseconds(400)));
  // Re-exported mid-session: this session goes on with the model it started with.
  fs::copy_file(std::string(IMP_BINARY_DIR) + "/fmus/oven.fmu", dir_ / "oven.fmu.new");
  fs::rename(dir_ / "oven.fmu.new", dir_ / "oven.fmu");
  const std::string stopped = request(ctl, R"({"cmd": "stop-session"})");
  ASSERT_NE(stopped.find("\"ok\": true"), std::string::npos) << stopped << daemonLog();
  EXPECT_NE(stopped.find("aborted"), std::string::npos) << "the running task ends as aborted: " << stopped;
  const fs::path session = dir_ / "out" / "studies" / "oven-usability" / "sessions" / "A01";
  std::ifstream in(session / "timeline.jsonl");
  std::vector<std::string> kinds;
  for (std::string line; std::getline(in, line);) {
    auto j = imp::json::parseJson(line, "timeline");
    ASSERT_TRUE(j) << line;
    kinds.push_back((*j)["kind"].get<std::string>());
  }
  for (const char* k : {"session_start", "operator", "task_start", "mark", "task_end", "session_end"})
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), k), kinds.end()) << k;
  EXPECT_TRUE(fs::exists(session / "session.json"));
  EXPECT_TRUE(fs::exists(session / "left.mp4")) << "the session's video, H.264 in MP4 by default";

  seen_.clear();
  const std::string next = request(ctl, R"({"cmd": "start-session", "name": "A02", "group": "A"})");
  EXPECT_NE(next.find("\"model_reloaded\": true"), std::string::npos) << next;
  ASSERT_TRUE(waitNotify("READY=1", 60)) << seen_;  // the reload that loads the new model
  EXPECT_NE(request(ctl, R"({"cmd": "stop-session"})").find("\"ok\": true"), std::string::npos);
  close(ctl);
  EXPECT_EQ(stop(), 0);
  EXPECT_TRUE(fs::exists(session.parent_path() / "A02" / "timeline.jsonl")) << "started on the reloaded pipeline";
}

TEST(DaemonCli, ABadConfigIsExitTwo) {
  const auto dir = fs::temp_directory_path() / ("imp_daemon_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "rig: {devices: {camera: {backend: v4l3}}}\n";
  auto r = imp::test::runImp("daemon --config " + (dir / "bad.yaml").string() + " --socket " +
                             (dir / "ctl.sock").string() + " --out " + (dir / "out").string());
  fs::remove_all(dir);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("unknown camera backend 'v4l3'"), std::string::npos) << r.output;
}

}  // namespace
