// `imp daemon --config FILE`: the station as a systemd service. READY=1 once the
// devices are open, WATCHDOG=1 from the frame loop (a stalled pipeline is restarted
// by systemd), STATUS= with fps and tracking mode, STOPPING=1 on the way out; a JSON
// lines control socket (status, load-prototype, start-session, next-task, mark,
// abort-task, answer, stop-session, reload, shutdown), passed by systemd or else at --socket, $XDG_RUNTIME_DIR/imp/control.sock or
// (as root) /run/imp/control.sock; SIGTERM stops cleanly, SIGHUP reloads the config.
// The sessions those requests start and stop: runtime/pipeline/session_desk.hpp.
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
#include "runtime/console/console_server.hpp"
#include "runtime/control/control_server.hpp"
#include "runtime/app/daemon.hpp"
#include "runtime/pipeline/loop_health.hpp"
#include "runtime/app/run_setup.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/app/systemd_protocol.hpp"
#include "runtime/control/control_client.hpp"
#include "runtime/core/allowed_roots.hpp"
#include "runtime/control/requests.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/core/log.hpp"
#include "runtime/core/presented_frame.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/run_config_stages.hpp"

namespace imp::app {
namespace {

volatile std::sig_atomic_t gStopSignal = 0, gReloadSignal = 0;
extern "C" void onDaemonSignal(int sig) {
  if (sig == SIGHUP)
    gReloadSignal = 1;
  else
    gStopSignal = 1;
}

}  // namespace

bool Daemon::stopping() const { return stop_ || gStopSignal; }
bool Daemon::reloading() const { return reload_ || gReloadSignal; }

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
  char status[160];
  const std::string session = desk_.session();
  {
    std::lock_guard lock(mutex_);
    std::snprintf(status, sizeof status, "WATCHDOG=1\nSTATUS=%s, %.1f fps, tracking %s%s%s", status_.state.c_str(),
                  status_.fps, status_.tracking.c_str(), session.empty() ? "" : ", session ", session.c_str());
  }
  // Sent without the lock: sd_notify blocks while the manager's queue is full (10 datagrams),
  // and the control thread must still answer meanwhile (found by the TSan run of the daemon test).
  sdNotify(status);
}

// The status counts of the runs before this one, which its own counts add to.
struct Daemon::RunBase {
  std::uint64_t frames = 0, switchEvents = 0, knobEvents = 0;
  TimestampNs startNs = 0;
};

Daemon::RunBase Daemon::beginRun(PreparedRun& prepared, int run) {
  desk_.beginRun(run, prepared.options.behavior, prepared.video);
  // Every run's presented frames go to the console's live view; a study session's too.
  prepared.options.hooks.onPresentedFrame = [live = liveView_, before = prepared.options.hooks.onPresentedFrame](const PresentedFrame& f) {
    if (before) before(f);
    live->offer(CompositedFrame{f.left, f.right, false, f.captureNs, f.sequence});
  };
  desk_.feed(prepared.options, run);
  std::lock_guard lock(mutex_);
  status_.state = "running";
  status_.error.clear();
  currentRun_ = run;
  return {status_.frames, status_.switchEvents, status_.knobEvents, monotonicNowNs()};
}

// The status, READY=1 and the watchdog from the loop's frames. READY=1 comes with the first
// frame: the devices are open and the stages built (the colour table and the compositor
// take a while), so a stop right after READY is quick.
void Daemon::followRun(pipeline::LoopOptions& options, bool first, bool& ready, const RunBase& base) {
  options.hooks.keepGoing = [this] { return !stopping() && !takeReloadSignal(); };
  options.hooks.onFrame = [this, first, &ready, base, &options](const pipeline::RunStats& stats,
                                                                const tracking::TrackingResult* pose) {
    if (!ready) {
      sdNotify(first ? "READY=1\nSTATUS=running" : "READY=1\nSTATUS=running (reloaded)");
      ready = true;
    }
    desk_.count(base.frames + stats.frames, base.switchEvents + stats.switchEvents, base.knobEvents + stats.encoderEvents);
    {
      std::lock_guard lock(mutex_);
      status_.frames = base.frames + stats.frames;
      status_.switchEvents = base.switchEvents + stats.switchEvents;
      status_.knobEvents = base.knobEvents + stats.encoderEvents;
      status_.fps = stats.frames / std::max(1e-9, nsToSeconds(monotonicNowNs() - base.startNs));
      status_.tracking = pose ? tracking::toString(pose->mode) : "none";
      pipeline::updateHealth(status_.health, stats, options);
    }
    pingWatchdog();
  };
}

DaemonStatus Daemon::runPipelineOnce(bool first) {
  auto log = log::get("daemon");
  DaemonStatus result;
  auto config = loadConfig();
  if (config) desk_.readConfig(*config);  // before the model is read: a change from here on is news
  const std::string runDir = nextRunDir();
  // The behaviour model is (re)started with the rig, so a reload picks up a changed model.
  Result<std::unique_ptr<PreparedRun>> prepared =
      config ? prepareRun(*config, runDir) : Result<std::unique_ptr<PreparedRun>>(std::unexpected(config.error()));
  if (!prepared) {
    result.state = "error";
    result.error = prepared.error().message;
    result.exitCode = exitCodeFor(prepared.error());
    log->error("{}", prepared.error().message);
    return result;
  }
  const int run = runs_;
  const RunBase base = beginRun(**prepared, run);
  bool ready = false;
  log->info("devices open, pipeline running ({})", args_.config);
  followRun((*prepared)->options, first, ready, base);
  auto stats = runPrepared(**prepared);
  desk_.endRun();  // from here no frame feeds a session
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

namespace {

void catchDaemonSignals() {
  struct sigaction sa{};
  sa.sa_handler = onDaemonSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

}  // namespace

// After a run: the idle wait where it did not end for a reload (the camera ended, failed, or
// a reload failed: a command is waited for), then the reload's notice.
void Daemon::afterRun(const DaemonStatus& outcome) {
  if (!reloading()) {
    {
      std::lock_guard lock(mutex_);
      status_.state = outcome.state;
      status_.error = outcome.error;
      status_.fps = 0;  // no frames come while idle or in error: the last run's rate is not now's
    }
    idle();
  }
  if (reloading()) {
    reload_ = false;
    gReloadSignal = 0;
    sdNotify("RELOADING=1");
    log::get("daemon")->info("reloading {}", args_.config);
  }
}

int Daemon::run() {
  auto log = log::get("daemon");
  catchDaemonSignals();
  auto handler = [this](const json::Json& r) { return handle(r); };
  const std::vector<int> passed = listenFds();
  auto path = !passed.empty() || !args_.socket.empty() ? Result<std::string>(args_.socket) : control::defaultSocketPath(true);
  if (!path) return reportError(path.error(), kExitUsage);
  auto server = passed.empty() ? control::ControlServer::listenAt(*path, handler) : control::ControlServer::adopt(passed[0], handler);
  if (!server) return reportError(server.error(), exitCodeFor(server.error()));
  log->info("control socket {}", passed.empty() ? *path : "from systemd");
  const std::unique_ptr<console::ConsoleServer> consoleServer = startConsole();
  for (bool first = true; !stopping(); first = false) {
    const DaemonStatus outcome = runPipelineOnce(first);
    if (first && outcome.state == "error") {
      sdNotify("STATUS=failed: " + outcome.error);
      return reportError({ErrorCode::InvalidArgument, outcome.error}, outcome.exitCode);
    }
    afterRun(outcome);
  }
  sdNotify("STOPPING=1");
  if (const std::string ended = desk_.close(); !ended.empty()) log->info("{}", ended);
  log->info("stopped");
  return kExitOk;
}

// The console beside the control socket, on the same dispatcher. A console that cannot
// start (its port taken) is a warning: the station runs, the control socket works.
std::unique_ptr<console::ConsoleServer> Daemon::startConsole() {
  if (args_.console == "off") return nullptr;
  console::ConsoleOptions o;
  const auto colon = args_.console.rfind(':');
  o.address = args_.console.substr(0, colon);
  o.port = colon == std::string::npos ? -1 : std::atoi(args_.console.c_str() + colon + 1);
  o.webRoot = args_.consoleWeb.empty() ? console::consolePagesDir() : args_.consoleWeb;
  o.outDir = args_.out;
  if (o.address.empty() || o.port < 0 || o.port > 65535) {
    log::get("console")->warn("--console '{}': expected ADDRESS:PORT or off; no console", args_.console);
    return nullptr;
  }
  auto server = console::ConsoleServer::start(o, [this](const json::Json& r) { return handle(r); }, liveView_);
  if (!server) {
    log::get("console")->warn("{}; the daemon runs without its console", server.error().message);
    return nullptr;
  }
  return std::move(*server);
}

std::string Daemon::statusReply() {
  std::lock_guard lock(mutex_);
  json::Json fields = {{"state", status_.state},
                       {"frames", status_.frames},
                       {"fps", json::fixed(status_.fps, 2)},
                       {"tracking", status_.tracking}};
  desk_.statusFields(fields);  // session, session_error, session_dir, task, study
  fields["config"] = args_.config;
  if (!status_.error.empty()) fields["error"] = status_.error;
  fields["run"] = currentRun_;  // the pipeline run: a reload starts the next, and its health anew
  fields.update(pipeline::healthJson(status_.health, args_.out));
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

// The new prototype is checked as the run would read it before anything is torn down:
// an invalid one is refused and the running pipeline goes on.
std::string Daemon::loadPrototype(const json::Json& request) {
  const auto asked = json::getString(request, "path");
  if (!asked) return errorReply("load-prototype needs \"path\"");
  auto config = app::loadConfig(args_.config);
  if (!config) return errorReply(config.error().message);
  auto path = config::confineToConfigRoots(*asked, args_.config, args_.out, "load-prototype \"path\"", true);
  if (!path) return errorReply(path.error().message);
  constexpr std::string_view kExpected = "not a valid prototype file";
  auto prototype = config::loadYaml(*path);
  if (!prototype) return control::unreadableReply(prototype.error(), *path, kExpected);
  config->set("prototype", *prototype);
  if (auto s = pipeline::validateRunConfig(*config); !s) return control::unreadableReply(s.error(), *path, kExpected);
  {
    std::lock_guard lock(mutex_);
    prototypeOverride_ = *path;
  }
  desk_.setPrototypeOverride(*path);
  reload_ = true;
  return okReply({{"prototype", *path}, {"reloading", true}});
}

// The config a reload would run, loaded and checked as a run checks it before it opens the
// devices (issue 30, hostile pass 3, case 30: an alias bomb replied ok and then the
// station stopped): a broken one is refused and the running pipeline goes on.
Status Daemon::checkReloadConfig() const {
  auto config = loadConfig();
  if (!config) return std::unexpected(config.error());
  return pipeline::validateRunConfig(*config);
}

// The error is told as load-prototype tells one: where, never what the file holds (the
// config may include files a socket client chose); the whole message goes to the log.
std::string Daemon::reloadRequest() {
  if (auto s = checkReloadConfig(); !s)
    return control::unreadableReply(s.error(), args_.config, "not a valid run config; the running pipeline goes on");
  reload_ = true;
  return okReply({{"reloading", true}});
}

// SIGHUP asks what the socket's reload asks, from the loop's thread: taken only for a
// config that passes, else said in the log and the service's STATUS=.
bool Daemon::takeReloadSignal() {
  if (!gReloadSignal) return reload_;
  gReloadSignal = 0;
  if (auto s = checkReloadConfig(); !s) {
    log::get("daemon")->error("SIGHUP: the config does not pass, the running pipeline goes on: {}", s.error().message);
    sdNotify("STATUS=reload refused: " + s.error().message);
    return reload_;
  }
  reload_ = true;
  return true;
}

std::string Daemon::handle(const json::Json& request) {
  const auto cmd = json::getString(request, "cmd");
  if (!cmd) return errorReply("a request needs \"cmd\" (status, load-prototype, start-session, next-task, mark, edit-mark, abort-task, answer, stop-session, reload, shutdown)");
  // The socket checks a request's fields as the console does (issue 30: {"cmd":"mark",
  // "notes":"..."} was taken and the note lost): a field it does not know is refused.
  if (control::findRequest(*cmd) != nullptr)
    if (auto s = control::checkRequest(request); !s) return errorReply(s.error().message);
  if (*cmd == "status") return statusReply();
  if (*cmd == "start-session") return desk_.start(request);
  if (*cmd == "stop-session") return desk_.stop();
  if (*cmd == "next-task" || *cmd == "abort-task" || *cmd == "mark" || *cmd == "answer" || *cmd == "edit-mark")
    return desk_.command(*cmd, request);
  if ((*cmd == "reload" || *cmd == "load-prototype") && desk_.studyRunning())
    return errorReply("session '" + desk_.session() + "' is running: stop it first (a session runs on one prototype and model)");
  if (*cmd == "reload") return reloadRequest();
  if (*cmd == "shutdown") return stop_ = true, okReply({{"stopping", true}});
  if (*cmd == "load-prototype") return loadPrototype(request);
  return errorReply("unknown command '" + *cmd + "' (status, load-prototype, start-session, next-task, mark, edit-mark, abort-task, answer, stop-session, reload, shutdown)");
}

Command addDaemonCommand(CLI::App& app) {
  auto args = std::make_shared<DaemonArgs>();
  CLI::App* cmd = app.add_subcommand("daemon", "Run as a systemd service with a control socket");
  cmd->add_option("--config", args->config, "Run config YAML")->required();
  cmd->add_option("--socket", args->socket,
                  "Control socket path when not socket-activated (default: $XDG_RUNTIME_DIR/imp/control.sock, "
                  "or /run/imp/control.sock as root)");
  cmd->add_option("--out", args->out, "Output directory (sessions, frames)")->capture_default_str();
  cmd->add_option("--console", args->console,
                  "The web console's ADDRESS:PORT (port 0: any free one), or off; another address than loopback "
                  "needs the operator token for every request")
      ->capture_default_str();
  cmd->add_option("--console-web", args->consoleWeb, "The console's pages (default: the installed or source console/)");
  cmd->add_option("--live-scale", args->liveScale,
                  "Size of each eye in the console's live view, of the calibrated eye (its JPEG is encoded off the loop)")
      ->check(CLI::Range(0.05, 1.0))
      ->capture_default_str();
  return {cmd, [args] {
            log::useJournaldFormat();
            Daemon daemon(*args);
            return daemon.run();
          }};
}

}  // namespace imp::app
