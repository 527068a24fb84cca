// `imp daemon --config FILE`: the station as a systemd service. READY=1 once the
// devices are open, WATCHDOG=1 from the frame loop (a stalled pipeline is restarted
// by systemd), STATUS= with fps and tracking mode, STOPPING=1 on the way out; a JSON
// lines control socket (status, load-prototype, start-session, stop-session, reload,
// shutdown), passed by systemd or else at --socket, $XDG_RUNTIME_DIR/imp/control.sock or
// (as root) /run/imp/control.sock; SIGTERM stops cleanly, SIGHUP reloads the config.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "runtime/app/command.hpp"
#include "runtime/app/control_server.hpp"
#include "runtime/app/run_setup.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/app/systemd_protocol.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/log.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/pipeline/frame_loop.hpp"

namespace imp::app {
namespace {

volatile std::sig_atomic_t gStopSignal = 0, gReloadSignal = 0;
extern "C" void onDaemonSignal(int sig) {
  if (sig == SIGHUP)
    gReloadSignal = 1;
  else
    gStopSignal = 1;
}

struct DaemonArgs {
  std::string config;
  std::string socket;  // empty: defaultSocketPath()
  std::string out = "out";
};

struct Status {
  std::string state = "starting";  // starting, running, idle, error
  std::string error;
  int exitCode = kExitFailure;  // of a failed first start: 2 for a config error
  // Counted over the daemon's life, across reloads, so a session's differences never
  // wrap when a reload restarts the pipeline's own counts.
  std::uint64_t frames = 0;
  double fps = 0;
  std::string tracking = "none";
  std::string session;
  std::uint64_t sessionStartFrames = 0, sessionStartSwitch = 0, sessionStartKnob = 0;
  std::uint64_t switchEvents = 0, knobEvents = 0;
  TimestampNs sessionStartNs = 0;
};

class Daemon {
 public:
  explicit Daemon(DaemonArgs args) : args_(std::move(args)) {}
  int run();

 private:
  std::string handle(const json::Json& request);
  std::string statusReply();
  std::string sessionCommand(bool start, const json::Json& request);
  std::string startSession(const json::Json& request);
  std::string stopSession(const std::string& ending);
  std::string loadPrototype(const json::Json& request);
  std::string nextRunDir();
  Result<ParamNode> loadConfig() const;
  Status runPipelineOnce(bool first);
  void idle();  // until stop or reload, pinging the watchdog
  bool stopping() const { return stop_ || gStopSignal; }
  bool reloading() const { return reload_ || gReloadSignal; }
  void pingWatchdog(bool force = false);

  DaemonArgs args_;
  std::atomic<bool> stop_{false}, reload_{false};
  mutable std::mutex mutex_;
  Status status_;
  std::optional<std::string> prototypeOverride_;
  int runs_ = 0;  // pipeline runs so far: each writes into a folder of its own
  TimestampNs watchdogNs_ = watchdogIntervalNs();
  TimestampNs lastPing_ = 0;
};

// Where the control socket goes when systemd passes none and --socket is not given: the
// user's runtime directory, or /run/imp for root (a user may not create folders there).
Result<std::string> defaultSocketPath() {
  std::string dir;
  if (const char* xdg = std::getenv("XDG_RUNTIME_DIR"); xdg != nullptr && xdg[0] != '\0')
    dir = std::string(xdg) + "/imp";
  else if (geteuid() == 0)
    dir = "/run/imp";
  else
    return fail(ErrorCode::InvalidArgument,
                "no place for the control socket: XDG_RUNTIME_DIR is not set and this is not root; pass --socket PATH");
  // 0700: only this user reaches the socket through the folder.
  if (mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
    return fail(ErrorCode::Io, dir + ": cannot create the control socket's folder: " + std::strerror(errno));
  return dir + "/control.sock";
}

Result<ParamNode> Daemon::loadConfig() const {
  auto config = app::loadConfig(args_.config);
  if (!config || !prototypeOverride_) return config;
  auto prototype = config::loadYaml(*prototypeOverride_);
  if (!prototype) return std::unexpected(prototype.error());
  config->set("prototype", *prototype);
  return config;
}

void Daemon::pingWatchdog(bool force) {
  const TimestampNs now = monotonicNowNs();
  if (watchdogNs_ == 0 || (!force && now - lastPing_ < watchdogNs_ / 2)) return;
  lastPing_ = now;
  std::lock_guard lock(mutex_);
  char status[160];
  std::snprintf(status, sizeof status, "WATCHDOG=1\nSTATUS=%s, %.1f fps, tracking %s%s%s", status_.state.c_str(),
                status_.fps, status_.tracking.c_str(), status_.session.empty() ? "" : ", session ", status_.session.c_str());
  sdNotify(status);
}

Status Daemon::runPipelineOnce(bool first) {
  auto log = log::get("daemon");
  Status result;
  auto config = loadConfig();
  Result<std::unique_ptr<PreparedRun>> prepared =
      config ? prepareRun(*config, nextRunDir()) : Result<std::unique_ptr<PreparedRun>>(std::unexpected(config.error()));
  if (!prepared) {
    result.state = "error";
    result.error = prepared.error().message;
    result.exitCode = exitCodeFor(prepared.error());
    log->error("{}", prepared.error().message);
    return result;
  }
  std::uint64_t baseFrames = 0, baseSwitch = 0, baseKnob = 0;
  {
    std::lock_guard lock(mutex_);
    status_.state = "running";
    status_.error.clear();
    baseFrames = status_.frames, baseSwitch = status_.switchEvents, baseKnob = status_.knobEvents;
  }
  // READY=1 comes with the first frame: the devices are open and the stages built (the
  // colour table and the compositor take a while), so a stop right after READY is quick.
  bool ready = false;
  log->info("devices open, pipeline running ({})", args_.config);
  // The behaviour model is (re)started with the rig, so a reload picks up a changed model.
  pipeline::LoopOptions& options = (*prepared)->options;
  const TimestampNs start = monotonicNowNs();
  options.hooks.keepGoing = [this] { return !stopping() && !reloading(); };
  options.hooks.onFrame = [this, start, first, &ready, baseFrames, baseSwitch, baseKnob](
                              const pipeline::RunStats& stats, const tracking::TrackingResult* pose) {
    if (!ready) {
      sdNotify(first ? "READY=1\nSTATUS=running" : "READY=1\nSTATUS=running (reloaded)");
      ready = true;
    }
    {
      std::lock_guard lock(mutex_);
      status_.frames = baseFrames + stats.frames;
      status_.switchEvents = baseSwitch + stats.switchEvents;
      status_.knobEvents = baseKnob + stats.encoderEvents;
      status_.fps = stats.frames / std::max(1e-9, nsToSeconds(monotonicNowNs() - start));
      status_.tracking = pose ? tracking::toString(pose->mode) : "none";
    }
    pingWatchdog();
  };
  pipeline::FrameLoop loop((*prepared)->rig, options);
  auto stats = loop.run();
  if (options.behavior) options.behavior->stop();
  result.state = stats ? "idle" : "error";
  if (!stats) result.error = stats.error().message, log->error("pipeline stopped: {}", result.error);
  // A reload whose pipeline never ran still ends the reload for the service manager.
  if (!ready && !first) sdNotify("READY=1\nSTATUS=" + (stats ? std::string("idle") : "failed: " + result.error));
  return result;
}

void Daemon::idle() {
  while (!stopping() && !reloading()) {
    pingWatchdog();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

int Daemon::run() {
  auto log = log::get("daemon");
  struct sigaction sa{};
  sa.sa_handler = onDaemonSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  auto handler = [this](const json::Json& r) { return handle(r); };
  const std::vector<int> passed = listenFds();
  auto path = !passed.empty() || !args_.socket.empty() ? Result<std::string>(args_.socket) : defaultSocketPath();
  if (!path) return reportError(path.error(), kExitUsage);
  auto server = passed.empty() ? ControlServer::listenAt(*path, handler) : ControlServer::adopt(passed[0], handler);
  if (!server) return reportError(server.error(), exitCodeFor(server.error()));
  log->info("control socket {}", passed.empty() ? *path : "from systemd");
  for (bool first = true; !stopping(); first = false) {
    const Status outcome = runPipelineOnce(first);
    if (first && outcome.state == "error") {
      sdNotify("STATUS=failed: " + outcome.error);
      return reportError({ErrorCode::InvalidArgument, outcome.error}, outcome.exitCode);
    }
    if (!reloading()) {
      {
        std::lock_guard lock(mutex_);
        status_.state = outcome.state;
        status_.error = outcome.error;
      }
      idle();  // the camera ended, failed, or a reload failed: wait for a command
    }
    if (reloading()) {
      reload_ = false;
      gReloadSignal = 0;
      sdNotify("RELOADING=1");
      log->info("reloading {}", args_.config);
    }
  }
  sdNotify("STOPPING=1");
  {
    std::lock_guard lock(mutex_);
    if (!status_.session.empty()) log->info("{}", stopSession("the daemon stopped"));
  }
  log->info("stopped");
  return kExitOk;
}

std::string Daemon::statusReply() {
  std::lock_guard lock(mutex_);
  json::Json fields = {{"state", status_.state},
                       {"frames", status_.frames},
                       {"fps", json::fixed(status_.fps, 2)},
                       {"tracking", status_.tracking},
                       {"session", status_.session.empty() ? json::Json(nullptr) : json::Json(status_.session)},
                       {"config", args_.config}};
  if (!status_.error.empty()) fields["error"] = status_.error;
  return okReply(fields);
}

// out/run-N, the first N not taken: a reload or a restart never overwrites the frames
// and video of an earlier run.
std::string Daemon::nextRunDir() {
  std::error_code ec;
  std::string dir;
  do dir = args_.out + "/run-" + std::to_string(++runs_);
  while (std::filesystem::exists(dir, ec));
  std::filesystem::create_directories(dir, ec);
  return dir;
}

// A session name becomes a file name: at most 64 bytes (UTF-8 welcome: "Jürgen"), no
// '/', no control characters, not hidden.
bool validSessionName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name.front() == '.') return false;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '/' || c == '\\' || u < 0x20 || u == 0x7f) return false;
  }
  return true;
}

std::string Daemon::startSession(const json::Json& request) {
  const auto name = json::getString(request, "name");
  if (!name || !validSessionName(*name))
    return errorReply("start-session needs \"name\": 1 to 64 bytes, no '/', no control characters, not starting "
                      "with '.' (it names a file)");
  if (!status_.session.empty()) return errorReply("session '" + status_.session + "' is running; stop it first");
  status_.session = *name;
  status_.sessionStartFrames = status_.frames;
  status_.sessionStartSwitch = status_.switchEvents;
  status_.sessionStartKnob = status_.knobEvents;
  status_.sessionStartNs = monotonicNowNs();
  return okReply({{"session", *name}});
}

// With the lock held. `ending` says why it ended when not by stop-session.
std::string Daemon::stopSession(const std::string& ending) {
  const std::string dir = args_.out + "/sessions";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  json::Json summary = {{"session", status_.session},
                        {"duration_s", json::fixed(nsToSeconds(monotonicNowNs() - status_.sessionStartNs), 3)},
                        {"frames", status_.frames - status_.sessionStartFrames},
                        {"switch_events", status_.switchEvents - status_.sessionStartSwitch},
                        {"knob_events", status_.knobEvents - status_.sessionStartKnob}};
  if (!ending.empty()) summary["ended"] = ending;
  const std::string path = dir + "/" + status_.session + ".json";
  if (auto s = pipeline::writeTextFile(path, json::formatJson(summary) + "\n"); !s) return errorReply(s.error().message);
  status_.session.clear();
  return okReply({{"summary", path}});
}

std::string Daemon::sessionCommand(bool start, const json::Json& request) {
  std::lock_guard lock(mutex_);
  if (start) return startSession(request);
  if (status_.session.empty()) return errorReply("no session is running");
  return stopSession("");
}

// The new prototype is checked as the run would read it before anything is torn down:
// an invalid one is refused and the running pipeline goes on.
std::string Daemon::loadPrototype(const json::Json& request) {
  const auto path = json::getString(request, "path");
  if (!path) return errorReply("load-prototype needs \"path\"");
  auto config = app::loadConfig(args_.config);
  if (!config) return errorReply(config.error().message);
  auto prototype = config::loadYaml(*path);
  if (!prototype) return errorReply(prototype.error().message);
  config->set("prototype", *prototype);
  if (auto s = checkRunConfig(*config); !s) return errorReply(s.error().message);
  auto product = loadProduct(*config);
  if (!product) return errorReply(product.error().message);
  pipeline::LoopOptions probe;
  if (auto s = configureStages(*config, *product, probe); !s) return errorReply(s.error().message);
  {
    std::lock_guard lock(mutex_);
    prototypeOverride_ = *path;
  }
  reload_ = true;
  return okReply({{"prototype", *path}, {"reloading", true}});
}

std::string Daemon::handle(const json::Json& request) {
  const auto cmd = json::getString(request, "cmd");
  if (!cmd) return errorReply("a request needs \"cmd\" (status, load-prototype, start-session, stop-session, reload, shutdown)");
  if (*cmd == "status") return statusReply();
  if (*cmd == "start-session") return sessionCommand(true, request);
  if (*cmd == "stop-session") return sessionCommand(false, request);
  if (*cmd == "reload") return reload_ = true, okReply({{"reloading", true}});
  if (*cmd == "shutdown") return stop_ = true, okReply({{"stopping", true}});
  if (*cmd == "load-prototype") return loadPrototype(request);
  return errorReply("unknown command '" + *cmd + "' (status, load-prototype, start-session, stop-session, reload, shutdown)");
}

}  // namespace

Command addDaemonCommand(CLI::App& app) {
  auto args = std::make_shared<DaemonArgs>();
  CLI::App* cmd = app.add_subcommand("daemon", "Run as a systemd service with a control socket");
  cmd->add_option("--config", args->config, "Run config YAML")->required();
  cmd->add_option("--socket", args->socket,
                  "Control socket path when not socket-activated (default: $XDG_RUNTIME_DIR/imp/control.sock, "
                  "or /run/imp/control.sock as root)");
  cmd->add_option("--out", args->out, "Output directory (sessions, frames)")->capture_default_str();
  return {cmd, [args] {
            log::useJournaldFormat();
            Daemon daemon(*args);
            return daemon.run();
          }};
}

}  // namespace imp::app
