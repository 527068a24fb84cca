#pragma once
// `imp daemon`'s parts (runtime/app/daemon_command.cpp): the station as a service - its
// pipeline runs, reloads, status and control requests. The sessions the operator starts and
// stops over the control socket while the pipeline runs are the session desk's
// (runtime/pipeline/session_desk.hpp).
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "runtime/app/command.hpp"
#include "runtime/console/console_server.hpp"
#include "runtime/pipeline/loop_health.hpp"
#include "runtime/app/run_setup.hpp"
#include "runtime/pipeline/session_desk.hpp"
#include "runtime/app/systemd_protocol.hpp"
#include "runtime/control/control_server.hpp"
#include "runtime/core/json.hpp"
#include "runtime/pipeline/frame_loop.hpp"

namespace imp::app {

// The daemon's replies are the control protocol's two shapes.
using control::errorReply;
using control::okReply;

struct DaemonArgs {
  std::string config;
  std::string socket;  // empty: defaultSocketPath()
  std::string out = "out";
  std::string console = "127.0.0.1:8470";  // the web console's address:port, or "off"
  std::string consoleWeb;                  // its pages (default: consolePagesDir())
  double liveScale = 0.5;                  // of each eye in the live view's JPEG
};

struct DaemonStatus {
  std::string state = "starting";  // starting, running, idle, error
  std::string error;
  int exitCode = kExitFailure;  // of a failed first start: 2 for a config error
  // Counted over the daemon's life, across reloads, so a session's differences never
  // wrap when a reload restarts the pipeline's own counts.
  std::uint64_t frames = 0;
  double fps = 0;
  std::string tracking = "none";
  std::uint64_t switchEvents = 0, knobEvents = 0;
  pipeline::LoopHealth health;  // of the pipeline run now going
};

class Daemon {
 public:
  explicit Daemon(DaemonArgs args) : args_(std::move(args)) {}
  int run();

 private:
  std::string handle(const json::Json& request);
  std::string statusReply();
  std::string loadPrototype(const json::Json& request);
  Status checkReloadConfig() const;
  std::string reloadRequest();
  bool takeReloadSignal();  // the loop's: a SIGHUP's reload, if its config passes
  std::string nextRunDir();
  Result<ParamNode> loadConfig() const;
  struct RunBase;
  RunBase beginRun(PreparedRun& prepared, int run);
  void followRun(pipeline::LoopOptions& options, bool first, bool& ready, const RunBase& base);
  DaemonStatus runPipelineOnce(bool first);
  void afterRun(const DaemonStatus& outcome);
  void idle();  // until stop or reload, pinging the watchdog
  bool stopping() const;  // shutdown, SIGTERM or SIGINT
  bool reloading() const;  // reload, load-prototype or SIGHUP
  void pingWatchdog(bool force = false);
  std::unique_ptr<console::ConsoleServer> startConsole();

  DaemonArgs args_;
  std::atomic<bool> stop_{false}, reload_{false};
  mutable std::mutex mutex_;
  DaemonStatus status_;
  std::optional<std::string> prototypeOverride_;
  int runs_ = 0;        // pipeline runs so far: each writes into a folder of its own
  int currentRun_ = 0;  // the one going, or the last
  // The sessions the operator starts and stops over the control socket (runtime/pipeline).
  pipeline::SessionDesk desk_{{args_.config, args_.out, [this] { reload_ = true; }}};
  // The console's live view, fed by every run's presented frames (the compositor's read-back
  // where it draws on a display's surface); copied only while a page watches.
  std::shared_ptr<console::FrameSlotLiveView> liveView_ = std::make_shared<console::FrameSlotLiveView>(15, 75, args_.liveScale);
  TimestampNs watchdogNs_ = watchdogIntervalNs();
  TimestampNs lastPing_ = 0;
};

}  // namespace imp::app
