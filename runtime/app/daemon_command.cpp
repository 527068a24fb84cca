// `imp daemon --config FILE`: the station as a systemd service. READY=1 once the
// devices are open, WATCHDOG=1 from the frame loop (a stalled pipeline is restarted
// by systemd), STATUS= with fps and tracking mode, STOPPING=1 on the way out; a JSON
// lines control socket (status, load-prototype, start-session, next-task, mark,
// abort-task, answer, stop-session, reload, shutdown), passed by systemd or else at --socket, $XDG_RUNTIME_DIR/imp/control.sock or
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
#include "runtime/app/console_server.hpp"
#include "runtime/app/control_server.hpp"
#include "runtime/app/daemon_health.hpp"
#include "runtime/app/run_setup.hpp"
#include "runtime/app/session_config.hpp"
#include "runtime/app/study_run.hpp"
#include "runtime/core/file_watch.hpp"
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
  std::string console = "127.0.0.1:8470";  // the web console's address:port, or "off"
  std::string consoleWeb;                  // its pages (default: consolePagesDir())
  double liveScale = 0.5;                  // of each eye in the live view's JPEG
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
  LoopHealth health;  // of the pipeline run now going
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
  std::string startStudySession(const json::Json& request, const std::string& participant);
  std::string sessionOperator(const std::string& cmd, const json::Json& request);
  std::string stopStudySession(const std::string& status);
  void feedSessions(pipeline::LoopOptions& options, int run);
  void watchModel(const ParamNode& config);
  bool studyRunning() const {
    std::lock_guard lock(mutex_);
    return runner_ != nullptr;
  }
  std::string currentSession() const {
    std::lock_guard lock(mutex_);
    return status_.session;
  }
  std::string loadPrototype(const json::Json& request);
  Result<std::string> confined(const std::string& path, std::string_view what, bool mustExist) const;
  std::string unreadable(const Error& e, const std::string& path, std::string_view expected) const;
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
  // The study session (issue 16), fed by the loop of run `runnerRun_` on: a session whose
  // model changed on disk starts with the next run, on the new model.
  std::shared_ptr<SessionRunner> runner_;
  int runnerRun_ = 0, currentRun_ = 0;
  bool pipelineRunning_ = false;
  std::string defaultStudy_, defaultStudyDir_;  // the config's session.study and session.dir
  std::string modelDescription_;                // the running config's model, for the timeline
  std::shared_ptr<behavior::Behavior> model_;  // the running run's, for checking a study against
  double cameraFps_ = 30;
  SessionVideoSetup video_;  // the current run's `video:` and eye size
  std::optional<FileWatch> modelWatch_;
  // The console's live view, fed by every run's presented frames (the compositor's read-back
  // where it draws on a display's surface); copied only while a page watches.
  std::shared_ptr<console::FrameSlotLiveView> liveView_ = std::make_shared<console::FrameSlotLiveView>(15, 75, args_.liveScale);
  std::unique_ptr<ConsoleServer> startConsole();
  TimestampNs watchdogNs_ = watchdogIntervalNs();
  TimestampNs lastPing_ = 0;
};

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
  {
    std::lock_guard lock(mutex_);
    std::snprintf(status, sizeof status, "WATCHDOG=1\nSTATUS=%s, %.1f fps, tracking %s%s%s", status_.state.c_str(),
                  status_.fps, status_.tracking.c_str(), status_.session.empty() ? "" : ", session ",
                  status_.session.c_str());
  }
  // Sent without the lock: sd_notify blocks while the manager's queue is full (10 datagrams),
  // and the control thread must still answer meanwhile (found by the TSan run of the daemon test).
  sdNotify(status);
}

Status Daemon::runPipelineOnce(bool first) {
  auto log = log::get("daemon");
  Status result;
  auto config = loadConfig();
  if (config) watchModel(*config);  // before the model is read: a change from here on is news
  const std::string runDir = nextRunDir();
  Result<std::unique_ptr<PreparedRun>> prepared =
      config ? prepareRun(*config, runDir) : Result<std::unique_ptr<PreparedRun>>(std::unexpected(config.error()));
  if (!prepared) {
    result.state = "error";
    result.error = prepared.error().message;
    result.exitCode = exitCodeFor(prepared.error());
    log->error("{}", prepared.error().message);
    return result;
  }
  std::uint64_t baseFrames = 0, baseSwitch = 0, baseKnob = 0;
  const int run = runs_;
  {
    std::lock_guard lock(mutex_);
    status_.state = "running";
    status_.error.clear();
    baseFrames = status_.frames, baseSwitch = status_.switchEvents, baseKnob = status_.knobEvents;
    model_ = (*prepared)->options.behavior;
    cameraFps_ = (*prepared)->rig.camera ? (*prepared)->rig.camera->mode().fps : 30.0;
    video_ = (*prepared)->video;
    currentRun_ = run;
    pipelineRunning_ = true;
  }
  feedSessions((*prepared)->options, run);
  // READY=1 comes with the first frame: the devices are open and the stages built (the
  // colour table and the compositor take a while), so a stop right after READY is quick.
  bool ready = false;
  log->info("devices open, pipeline running ({})", args_.config);
  // The behaviour model is (re)started with the rig, so a reload picks up a changed model.
  pipeline::LoopOptions& options = (*prepared)->options;
  const TimestampNs start = monotonicNowNs();
  options.hooks.keepGoing = [this] { return !stopping() && !reloading(); };
  options.hooks.onFrame = [this, start, first, &ready, baseFrames, baseSwitch, baseKnob, &options](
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
      updateHealth(status_.health, stats, options);
    }
    pingWatchdog();
  };
  pipeline::FrameLoop loop((*prepared)->rig, options);
  auto stats = loop.run();
  {
    std::lock_guard lock(mutex_);
    pipelineRunning_ = false;  // from here no frame feeds a session
    model_.reset();
  }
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
  auto path = !passed.empty() || !args_.socket.empty() ? Result<std::string>(args_.socket) : control::defaultSocketPath(true);
  if (!path) return reportError(path.error(), kExitUsage);
  auto server = passed.empty() ? ControlServer::listenAt(*path, handler) : ControlServer::adopt(passed[0], handler);
  if (!server) return reportError(server.error(), exitCodeFor(server.error()));
  log->info("control socket {}", passed.empty() ? *path : "from systemd");
  const std::unique_ptr<ConsoleServer> consoleServer = startConsole();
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
    if (!runner_ && !status_.session.empty()) log->info("{}", stopSession("the daemon stopped"));
  }
  if (runner_) log->info("{}", stopStudySession("stopped"));
  log->info("stopped");
  return kExitOk;
}

// The console beside the control socket, on the same dispatcher. A console that cannot
// start (its port taken) is a warning: the station runs, the control socket works.
std::unique_ptr<ConsoleServer> Daemon::startConsole() {
  if (args_.console == "off") return nullptr;
  ConsoleOptions o;
  const auto colon = args_.console.rfind(':');
  o.address = args_.console.substr(0, colon);
  o.port = colon == std::string::npos ? -1 : std::atoi(args_.console.c_str() + colon + 1);
  o.webRoot = args_.consoleWeb.empty() ? consolePagesDir() : args_.consoleWeb;
  o.outDir = args_.out;
  if (o.address.empty() || o.port < 0 || o.port > 65535) {
    log::get("console")->warn("--console '{}': expected ADDRESS:PORT or off; no console", args_.console);
    return nullptr;
  }
  auto server = ConsoleServer::start(o, [this](const json::Json& r) { return handle(r); }, liveView_);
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
                       {"tracking", status_.tracking},
                       {"session", status_.session.empty() ? json::Json(nullptr) : json::Json(status_.session)},
                       {"config", args_.config}};
  if (!status_.error.empty()) fields["error"] = status_.error;
  if (runner_)
    if (auto failing = runner_->writeFailure()) fields["session_error"] = "the timeline is losing lines: " + *failing;
  fields["session_dir"] = runner_ ? json::Json(runner_->dir()) : json::Json(nullptr);
  fields["task"] = runner_ ? runner_->progressJson() : json::Json(nullptr);
  fields["study"] = runner_ ? json::Json(runner_->studyFile()) : defaultStudy_.empty() ? json::Json(nullptr) : json::Json(defaultStudy_);
  fields["run"] = currentRun_;  // the pipeline run: a reload starts the next, and its health anew
  fields.update(healthJson(status_.health, args_.out));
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

std::string Daemon::startSession(const json::Json& request) {
  const auto name = json::getString(request, "name");
  if (!name || !validParticipantId(*name))
    return errorReply("start-session needs \"name\": 1 to 64 bytes, no '/', no control characters, not starting "
                      "with '.' (it names a file)");
  if (!status_.session.empty()) return errorReply("session '" + status_.session + "' is running; stop it first");
  // A participant's results are never written over (issue 30: a second p1 replaced p1.json).
  std::error_code ec;
  if (const std::string kept = args_.out + "/sessions/" + *name + ".json"; std::filesystem::exists(kept, ec))
    return errorReply("participant '" + *name + "' already has a session in " + kept +
                      ": give another id, or move that file away");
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
  // Checked at start-session too; a file put there since is kept and this one numbered.
  std::string path = dir + "/" + status_.session + ".json";
  for (int n = 2; std::filesystem::exists(path, ec); ++n) path = dir + "/" + status_.session + "." + std::to_string(n) + ".json";
  if (auto s = pipeline::writeTextFile(path, json::formatJson(summary) + "\n"); !s) return errorReply(s.error().message);
  status_.session.clear();
  return okReply({{"summary", path}});
}

std::string Daemon::sessionCommand(bool start, const json::Json& request) {
  {
    std::unique_lock lock(mutex_);
    if (!runner_) {
      if (start) {
        const auto name = json::getString(request, "name").value_or(json::getString(request, "participant").value_or(""));
        const bool study = request.contains("study") || request.contains("group") || !defaultStudy_.empty();
        if (!study || !validParticipantId(name) || !status_.session.empty()) return startSession(request);
        lock.unlock();  // a study session reads files: never with the loop's lock held
        return startStudySession(request, name);
      }
      if (status_.session.empty()) return errorReply("no session is running");
      return stopSession("");
    }
    if (start) return errorReply("session '" + status_.session + "' is running; stop it first");
  }
  return stopStudySession("stopped");
}

// The new prototype is checked as the run would read it before anything is torn down:
// an invalid one is refused and the running pipeline goes on.
std::string Daemon::loadPrototype(const json::Json& request) {
  const auto asked = json::getString(request, "path");
  if (!asked) return errorReply("load-prototype needs \"path\"");
  auto config = app::loadConfig(args_.config);
  if (!config) return errorReply(config.error().message);
  auto path = confined(*asked, "load-prototype \"path\"", true);
  if (!path) return errorReply(path.error().message);
  constexpr std::string_view kExpected = "not a valid prototype file";
  auto prototype = config::loadYaml(*path);
  if (!prototype) return unreadable(prototype.error(), *path, kExpected);
  config->set("prototype", *prototype);
  if (auto s = checkRunConfig(*config); !s) return unreadable(s.error(), *path, kExpected);
  auto product = loadProduct(*config);
  if (!product) return unreadable(product.error(), *path, kExpected);
  pipeline::LoopOptions probe;
  if (auto s = configureStages(*config, *product, probe); !s) return unreadable(s.error(), *path, kExpected);
  {
    std::lock_guard lock(mutex_);
    prototypeOverride_ = *path;
  }
  reload_ = true;
  return okReply({{"prototype", *path}, {"reloading", true}});
}

// A path named over the socket, resolved and inside the config's daemon.allowed_roots.
Result<std::string> Daemon::confined(const std::string& path, std::string_view what, bool mustExist) const {
  auto config = app::loadConfig(args_.config);
  if (!config) return std::unexpected(config.error());
  auto roots = config::allowedRoots(*config, args_.config, args_.out);
  if (!roots) return std::unexpected(roots.error());
  return config::confinePath(path, *roots, what, mustExist);
}

// The reply to a file named over the socket that did not read: where and what, never the
// text (the log, which only the station's admins read, has the whole error).
std::string Daemon::unreadable(const Error& e, const std::string& path, std::string_view expected) const {
  log::get("daemon")->warn("{}", e.message);
  return errorReply(config::withoutFileContent(e, path, expected).message);
}

// Study sessions (issue 16). The loop feeds the runner of the run it belongs to; the
// control thread only posts to it, and ends it itself only when no loop runs.
void Daemon::feedSessions(pipeline::LoopOptions& options, int run) {
  std::shared_ptr<behavior::Behavior> model = options.behavior;
  auto current = [this, run]() -> std::shared_ptr<SessionRunner> {
    std::lock_guard lock(mutex_);
    return runner_ && runnerRun_ <= run ? runner_ : nullptr;
  };
  options.hooks.onEvents = [current, model](const pipeline::FrameEvents& f) {
    if (auto r = current()) r->onEvents(f, model.get());
  };
  options.hooks.onPresentedFrame = [current, live = liveView_](const PresentedFrame& f) {
    live->offer(CompositedFrame{f.left, f.right, false, f.captureNs, f.sequence});
    if (auto r = current()) r->onPresented(f);
  };
}

// The FMU the config runs, watched from before it is loaded: a re-export is news at the
// next session start.
void Daemon::watchModel(const ParamNode& config) {
  std::string path;
  if (auto section = config.atPath({"prototype", "behavior"}); section)
    if (auto b = behavior::parseBehaviorConfig(**section); b && b->kind == "fmu") path = b->fmuPath;
  std::lock_guard lock(mutex_);
  if (const ParamNode* study = config.find("session")) {
    if (auto f = study->get<std::string>("study"); f) defaultStudy_ = config::resolveRelative(study->file(), *f);
    if (auto d = study->get<std::string>("dir"); d) defaultStudyDir_ = *d;
  }
  modelDescription_ = modelOf(config);
  if (path.empty()) return modelWatch_.reset();
  if (modelWatch_ && modelWatch_->path() == std::filesystem::absolute(path).string()) {
    modelWatch_->changed();  // drained: this run loads what is on disk now
    return;
  }
  auto watch = FileWatch::watch(path);
  if (!watch) log::get("daemon")->warn("{} (a re-exported model is then picked up by reload only)", watch.error().message);
  if (watch) modelWatch_.emplace(std::move(*watch));
  else modelWatch_.reset();
}

std::string Daemon::startStudySession(const json::Json& request, const std::string& participant) {
  SessionConfig c;
  c.participant = participant;
  c.group = json::getString(request, "group").value_or("");
  c.where = "start-session";
  std::shared_ptr<behavior::Behavior> model;
  SessionVideoSetup video;
  bool modelChanged = false;
  {
    std::lock_guard lock(mutex_);
    if (runner_) return errorReply("session '" + status_.session + "' is running; stop it first");
    c.studyFile = json::getString(request, "study").value_or(defaultStudy_);
    c.studyDir = json::getString(request, "dir").value_or(defaultStudyDir_);
    c.model = modelDescription_;
    model = model_, video = video_;
    modelChanged = modelWatch_ && modelWatch_->changed();
  }
  if (c.studyFile.empty()) return errorReply("start-session: no study (give \"study\", or session.study in the config)");
  if (c.group.empty()) return errorReply("start-session with a study needs \"group\"");
  const bool askedStudy = request.contains("study");
  if (askedStudy) {
    auto study = confined(c.studyFile, "start-session \"study\"", true);
    if (!study) return errorReply(study.error().message);
    c.studyFile = *study;
  }
  if (request.contains("dir")) {  // written to: relative to --out, as prepareSession takes it
    const std::filesystem::path dir(c.studyDir);
    auto inside = confined(dir.is_absolute() ? c.studyDir : args_.out + "/" + c.studyDir, "start-session \"dir\"", false);
    if (!inside) return errorReply(inside.error().message);
    c.studyDir = *inside;
  }
  auto a = prepareSession(c, args_.config, args_.out, model.get(), video);
  if (!a) return askedStudy ? unreadable(a.error(), c.studyFile, "not a valid study for this session") : errorReply(a.error().message);
  {
    std::lock_guard lock(mutex_);
    runner_ = a->runner;
    runnerRun_ = modelChanged ? currentRun_ + 1 : currentRun_;
    status_.session = participant;
  }
  if (modelChanged) {
    log::get("daemon")->info("the model changed on disk: session '{}' starts on it after a reload", participant);
    reload_ = true;
  }
  return okReply({{"session", participant}, {"dir", a->sessionDir}, {"model_reloaded", modelChanged}});
}

std::string Daemon::sessionOperator(const std::string& cmd, const json::Json& request) {
  study::OperatorCommand c;
  c.cmd = cmd;
  c.note = json::getString(request, "note").value_or("");
  if (cmd == "answer") {
    const auto q = json::getString(request, "questionnaire"), item = json::getString(request, "item");
    const auto v = request.find("value");
    if (!q || !item || v == request.end() || !v->is_number())
      return errorReply("answer needs \"questionnaire\", \"item\" and a number \"value\"");
    c.questionnaire = *q, c.item = *item, c.value = v->get<double>();
  }
  c.type = json::getString(request, "type").value_or("");
  if (cmd == "edit-mark") {
    const auto m = request.find("mark");
    if (m == request.end() || !m->is_number_integer() || c.note.empty())
      return errorReply("edit-mark needs \"mark\" (a mark's number) and \"note\"");
    c.mark = m->get<std::int64_t>();
  }
  std::lock_guard lock(mutex_);
  if (!runner_) return errorReply(cmd + ": no study session is running");
  if (auto s = runner_->check(c); !s) return errorReply(s.error().message);
  const std::int64_t mark = runner_->post(c);
  json::Json reply = {{"queued", cmd}};  // applied at the next frame, on the loop's thread
  if (mark >= 0) reply["mark"] = mark;
  return okReply(reply);
}

std::string Daemon::stopStudySession(const std::string& status) {
  std::shared_ptr<SessionRunner> runner;
  {
    std::lock_guard lock(mutex_);
    runner = runner_;
  }
  if (!runner) return errorReply("no session is running");
  runner->requestEnd(status);
  for (int i = 0; i < 500 && !runner->finished(); ++i) {
    bool fed = false;
    {
      std::lock_guard lock(mutex_);
      fed = pipelineRunning_ && runnerRun_ <= currentRun_;
    }
    if (!fed) {
      runner->finish(status);  // no loop feeds it: ended here
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!runner->finished()) return errorReply("the session did not end within 5 s: it ends with the next frame");
  auto outcome = runner->outcome();
  std::lock_guard lock(mutex_);
  runner_.reset();
  status_.session.clear();
  if (!outcome) return errorReply(outcome.error().message);
  return okReply({{"summary", runner->dir() + "/session.json"}, {"tasks", (*outcome)["tasks"]}});
}

std::string Daemon::handle(const json::Json& request) {
  const auto cmd = json::getString(request, "cmd");
  if (!cmd) return errorReply("a request needs \"cmd\" (status, load-prototype, start-session, next-task, mark, edit-mark, abort-task, answer, stop-session, reload, shutdown)");
  // The socket checks a request's fields as the console does (issue 30: {"cmd":"mark",
  // "notes":"..."} was taken and the note lost): a field it does not know is refused.
  if (control::findRequest(*cmd) != nullptr)
    if (auto s = control::checkRequest(request); !s) return errorReply(s.error().message);
  if (*cmd == "status") return statusReply();
  if (*cmd == "start-session") return sessionCommand(true, request);
  if (*cmd == "stop-session") return sessionCommand(false, request);
  if (*cmd == "next-task" || *cmd == "abort-task" || *cmd == "mark" || *cmd == "answer" || *cmd == "edit-mark")
    return sessionOperator(*cmd, request);
  if ((*cmd == "reload" || *cmd == "load-prototype") && studyRunning())
    return errorReply("session '" + currentSession() + "' is running: stop it first (a session runs on one prototype and model)");
  if (*cmd == "reload") return reload_ = true, okReply({{"reloading", true}});
  if (*cmd == "shutdown") return stop_ = true, okReply({{"stopping", true}});
  if (*cmd == "load-prototype") return loadPrototype(request);
  return errorReply("unknown command '" + *cmd + "' (status, load-prototype, start-session, next-task, mark, edit-mark, abort-task, answer, stop-session, reload, shutdown)");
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
