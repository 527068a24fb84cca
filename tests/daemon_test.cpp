// `imp daemon` under a stand-in service manager: notified, serving the control socket (also
// socket-activated and in XDG_RUNTIME_DIR), reloading, stopped by SIGTERM; a client that never
// reads; a bad config.
#include <gtest/gtest.h>

#include "tests/daemon_fixture.hpp"

namespace {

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
