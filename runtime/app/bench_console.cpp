#include "runtime/app/bench_console.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "runtime/app/command.hpp"
#include "runtime/bench/console_bench.hpp"
#include "runtime/core/json.hpp"

namespace imp::app {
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

Result<bench::ConsoleBenchOptions> waitForConsole(const std::string& out, pid_t daemon) {
  const std::string where = out + "/daemon/console.json";
  for (int i = 0; i < 600; ++i, std::this_thread::sleep_for(std::chrono::milliseconds(100))) {
    if (waitpid(daemon, nullptr, WNOHANG) == daemon) return fail(ErrorCode::Internal, "the daemon exited; see " + out + "/daemon.log");
    std::ifstream in(where);
    auto j = json::parseJson(std::string(std::istreambuf_iterator<char>(in), {}), where);
    if (!j || !j->is_object()) continue;
    bench::ConsoleBenchOptions o;
    const std::string url = j->value("url", "");
    o.port = std::atoi(url.c_str() + url.rfind(':') + 1);
    std::ifstream token(j->value("token_file", ""));
    std::getline(token, o.token);
    return o;
  }
  return fail(ErrorCode::Timeout, "the daemon's console did not start within 60 s; see " + out + "/daemon.log");
}

Result<std::pair<bench::ConsolePhase, bench::ConsolePhase>> runPhases(bench::ConsoleBenchOptions o, const BenchConsoleArgs& args) {
  o.phaseS = args.seconds;
  std::cerr << "bench console: phase 1/2, no observers, " << args.seconds << " s\n";
  auto none = bench::runConsolePhase(o, 0, "bench-none");
  if (!none) return std::unexpected(none.error());
  if (args.watchSeconds > 0) o.phaseS = args.watchSeconds;
  std::cerr << "bench console: phase 2/2, " << args.observers << " observers, " << o.phaseS << " s\n";
  auto watched = bench::runConsolePhase(o, args.observers, "bench-observed");
  if (!watched) return std::unexpected(watched.error());
  return std::make_pair(*none, *watched);
}

}  // namespace

CLI::App* addBenchConsole(CLI::App& bench, BenchConsoleArgs& a) {
  CLI::App* c = bench.add_subcommand("console", "Web console observers (live view + events) vs none: the frame loop's cost");
  c->add_flag("--json", a.json, "Print figures as JSON");
  c->add_option("--config", a.config, "Run config with a session.study (default: the oven study, 30 Hz sim rig)");
  c->add_option("--observers", a.observers, "Observers in the second phase")->check(CLI::Range(1, 20))->capture_default_str();
  c->add_option("--seconds", a.seconds, "Length of each phase")->check(CLI::Range(2.0, 3600.0))->capture_default_str();
  c->add_option("--watch-seconds", a.watchSeconds,
                 "Length of the observed phase (default: --seconds); 3600 answers the RSS target of an hour")
      ->check(CLI::Range(2.0, 7200.0));
  c->add_option("--out", a.out, "Folder for the daemon's files")->capture_default_str();
  return c;
}

int benchConsole(const BenchConsoleArgs& args) {
  std::error_code ec;
  fs::remove_all(args.out + "/daemon", ec);
  fs::create_directories(args.out, ec);
  if (ec) return reportError({ErrorCode::Io, args.out + ": cannot create: " + ec.message()}, kExitFailure);
  const pid_t daemon = startDaemon(args.config.empty() ? writeDefaultConfig(args.out) : args.config, args.out);
  auto options = waitForConsole(args.out, daemon);
  if (options) options->daemonPid = daemon;
  auto phases = options ? runPhases(*options, args) : Result<std::pair<bench::ConsolePhase, bench::ConsolePhase>>(std::unexpected(options.error()));
  kill(daemon, SIGTERM);
  waitpid(daemon, nullptr, 0);
  if (!phases) return reportError(phases.error(), kExitFailure);
  const auto& [none, watched] = *phases;
  std::cout << (args.json ? bench::consoleBenchJson(none, watched) : bench::consoleBenchTable(none, watched));
  return kExitOk;
}

}  // namespace imp::app
