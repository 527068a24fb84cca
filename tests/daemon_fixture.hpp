#pragma once
// The `imp daemon` the daemon tests start: under a stand-in service manager (a datagram socket as
// NOTIFY_SOCKET), its control socket driven as a client would drive it, stopped by SIGTERM.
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

}  // namespace
