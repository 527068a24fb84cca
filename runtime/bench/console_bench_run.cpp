#include "runtime/bench/console_bench_run.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "runtime/core/json.hpp"

namespace imp::bench {
namespace {

namespace fs = std::filesystem;

// The oven study on the default sim rig (30 Hz), rendering off: the station's frame loop
// with a session's timeline, and frames enough for a 10 fps live view.
std::string writeDefaultConfig(const std::string& out) {
  const std::string cfg = fs::absolute(IMP_CONSOLE_SOURCE_DIR "/../config").lexically_normal().string();
  const std::string path = out + "/run.yaml";
  std::ofstream(path) << "rig: !include " << cfg << "/sim/rig.yaml\nboard: !include " << cfg
                      << "/boards/hot-mixer-desk.yaml\nprototype: !include " << cfg << "/prototypes/oven.yaml\n"
                      << "scenario: !include " << cfg << "/sim/scenarios/oven-demo.yaml\nrender: {enabled: false}\n"
                      << "session: {study: " << cfg << "/studies/oven-usability.yaml}\n";
  return path;
}

// The daemon as a child of this process, its console on a free loopback port.
pid_t startDaemon(const std::string& config, const std::string& out) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const std::string log = out + "/daemon.log", dout = out + "/daemon", sock = out + "/ctl.sock";
  if (!std::freopen(log.c_str(), "w", stderr)) _exit(126);
  execl("/proc/self/exe", "imp", "daemon", "--config", config.c_str(), "--out", dout.c_str(), "--socket", sock.c_str(),
        "--console", "127.0.0.1:0", static_cast<char*>(nullptr));
  _exit(127);
}

Result<ConsoleBenchOptions> waitForConsole(const std::string& out, pid_t daemon) {
  const std::string where = out + "/daemon/console.json";
  for (int i = 0; i < 600; ++i, std::this_thread::sleep_for(std::chrono::milliseconds(100))) {
    if (waitpid(daemon, nullptr, WNOHANG) == daemon) return fail(ErrorCode::Internal, "the daemon exited; see " + out + "/daemon.log");
    std::ifstream in(where);
    auto j = json::parseJson(std::string(std::istreambuf_iterator<char>(in), {}), where);
    if (!j || !j->is_object()) continue;
    ConsoleBenchOptions o;
    const std::string url = j->value("url", "");
    o.port = std::atoi(url.c_str() + url.rfind(':') + 1);
    std::ifstream token(j->value("token_file", ""));
    std::getline(token, o.token);
    return o;
  }
  return fail(ErrorCode::Timeout, "the daemon's console did not start within 60 s; see " + out + "/daemon.log");
}

Result<std::pair<ConsolePhase, ConsolePhase>> runPhases(ConsoleBenchOptions o, const ConsoleBenchRun& args) {
  o.phaseS = args.seconds;
  std::cerr << "bench console: phase 1/2, no observers, " << args.seconds << " s\n";
  auto none = runConsolePhase(o, 0, "bench-none");
  if (!none) return std::unexpected(none.error());
  if (args.watchSeconds > 0) o.phaseS = args.watchSeconds;
  std::cerr << "bench console: phase 2/2, " << args.observers << " observers, " << o.phaseS << " s\n";
  auto watched = runConsolePhase(o, args.observers, "bench-observed");
  if (!watched) return std::unexpected(watched.error());
  return std::make_pair(*none, *watched);
}

}  // namespace

Status runConsoleBench(const ConsoleBenchRun& args) {
  std::error_code ec;
  fs::remove_all(args.out + "/daemon", ec);
  fs::create_directories(args.out, ec);
  if (ec) return fail(ErrorCode::Io, args.out + ": cannot create: " + ec.message());
  const pid_t daemon = startDaemon(args.config.empty() ? writeDefaultConfig(args.out) : args.config, args.out);
  auto options = waitForConsole(args.out, daemon);
  if (options) options->daemonPid = daemon;
  auto phases = options ? runPhases(*options, args) : Result<std::pair<ConsolePhase, ConsolePhase>>(std::unexpected(options.error()));
  kill(daemon, SIGTERM);
  waitpid(daemon, nullptr, 0);
  if (!phases) return std::unexpected(phases.error());
  const auto& [none, watched] = *phases;
  std::cout << (args.json ? consoleBenchJson(none, watched) : consoleBenchTable(none, watched));
  return {};
}

}  // namespace imp::bench
