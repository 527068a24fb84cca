#pragma once
// A real `imp daemon` on the simulated rig for the tests that drive it from outside
// (`imp ctl`, the console): started on a study config of its own folder, waited for until
// its pipeline runs, killed at the end.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "tests/run_imp.hpp"
#include "tests/time_scale.hpp"

namespace imp::test {

class DaemonProcess {
 public:
  // The oven study on the study rig (10 Hz, nothing rendered), its FMU in `dir`.
  explicit DaemonProcess(std::filesystem::path dir) : dir_(std::move(dir)) {
    namespace fs = std::filesystem;
    fs::create_directories(dir_);
    const std::string cfg = IMP_TEST_CONFIG_DIR;
    std::ofstream(dir_ / "run.yaml") << "rig: !include " << cfg << "/sim/rig-study.yaml\n"
                                     << "board: !include " << cfg << "/boards/hot-mixer-desk.yaml\n"
                                     << "prototype: !include " << cfg << "/prototypes/oven.yaml\n"
                                     << "scenario: !include " << cfg << "/sim/scenarios/oven-demo.yaml\n"
                                     << "render: {enabled: false}\n"
                                     << "session: {study: " << cfg << "/studies/oven-usability.yaml}\n";
  }
  ~DaemonProcess() {
    if (pid_ > 0) kill(pid_, SIGKILL), waitpid(pid_, nullptr, 0);
  }

  std::string socket() const { return (dir_ / "ctl.sock").string(); }
  std::string out() const { return (dir_ / "out").string(); }
  std::string log() const {
    std::ifstream in(dir_ / "daemon.log");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  // Starts it and waits (up to 60 s, scaled) until `imp ctl status` says it runs.
  bool start(const std::vector<std::string>& extra = {}) {
    pid_ = fork();
    if (pid_ == 0) {
      const std::string imp = std::string(IMP_BINARY_DIR) + "/runtime/app/imp";
      const std::string config = (dir_ / "run.yaml").string(), out = this->out(), sock = socket();
      std::freopen((dir_ / "daemon.log").c_str(), "w", stderr);
      std::vector<const char*> argv{imp.c_str(), "daemon", "--config", config.c_str(), "--out", out.c_str(), "--socket",
                                    sock.c_str(), "--console", "off"};
      for (const std::string& e : extra) argv.push_back(e.c_str());
      argv.push_back(nullptr);
      execv(imp.c_str(), const_cast<char* const*>(argv.data()));
      _exit(127);
    }
    return waitRunning();
  }

  // Waits until `imp ctl status` says the pipeline runs (after a start or a reload).
  bool waitRunning() {
    for (int i = 0; i < static_cast<int>(600 * timeScale()); ++i) {
      auto r = runImpSplit("ctl --socket " + socket() + " status --json");
      if (r.exitCode == 0 && r.stdoutText.find("\"running\"") != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

  // Waits for the daemon to exit (after a shutdown); its exit status, -1 if it did not.
  int wait(double seconds) {
    for (int i = 0; i < static_cast<int>(seconds * 100 * timeScale()); ++i) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }

 private:
  std::filesystem::path dir_;
  pid_t pid_ = -1;
};

}  // namespace imp::test
