#pragma once
// `imp daemon`'s parts (runtime/app/daemon_command.cpp): the station as a service - its
// pipeline runs, reloads, status and control requests - and, in daemon_sessions.cpp, the
// sessions the operator starts and stops over the control socket while the pipeline runs.
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "runtime/app/command.hpp"
#include "runtime/console/console_server.hpp"
#include "runtime/pipeline/loop_health.hpp"
#include "runtime/app/run_setup.hpp"
#include "runtime/pipeline/session_feed.hpp"
#include "runtime/study/session_config.hpp"
#include "runtime/study/session_runner.hpp"
#include "runtime/app/systemd_protocol.hpp"
#include "runtime/control/control_server.hpp"
#include "runtime/core/file_watch.hpp"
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
  std::string session;
  std::uint64_t sessionStartFrames = 0, sessionStartSwitch = 0, sessionStartKnob = 0;
  std::uint64_t switchEvents = 0, knobEvents = 0;
  TimestampNs sessionStartNs = 0;
  pipeline::LoopHealth health;  // of the pipeline run now going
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
  struct StudyStart {
    study::SessionConfig config;
    std::shared_ptr<behavior::Behavior> model;
    study::SessionVideoSetup video;
    bool modelChanged = false;
  };
  Result<StudyStart> studyStartOf(const json::Json& request, const std::string& participant);
  std::string startStudySession(const json::Json& request, const std::string& participant);
  Status confineStudyPaths(const json::Json& request, study::SessionConfig& c) const;
  std::string sessionOperator(const std::string& cmd, const json::Json& request);
  std::string stopStudySession(const std::string& status);
  void feedSessions(pipeline::LoopOptions& options, int run);
  void watchModel(const ParamNode& config);
  // The study session's runner (null: none); with mutex_ held.
  study::SessionRunner* runner() const { return feed_ ? feed_->runner().get() : nullptr; }
  bool studyRunning() const {
    std::lock_guard lock(mutex_);
    return feed_ != nullptr;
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
  struct RunBase;
  RunBase beginRun(PreparedRun& prepared, int run);
  void followRun(pipeline::LoopOptions& options, bool first, bool& ready, const RunBase& base);
  DaemonStatus runPipelineOnce(bool first);
  void afterRun(const DaemonStatus& outcome);
  void idle();  // until stop or reload, pinging the watchdog
  bool stopping() const;  // shutdown, SIGTERM or SIGINT
  bool reloading() const;  // reload, load-prototype or SIGHUP
  void pingWatchdog(bool force = false);

  DaemonArgs args_;
  std::atomic<bool> stop_{false}, reload_{false};
  mutable std::mutex mutex_;
  DaemonStatus status_;
  std::optional<std::string> prototypeOverride_;
  int runs_ = 0;  // pipeline runs so far: each writes into a folder of its own
  // The study session (issue 16), fed by the loop of run `runnerRun_` on: a session whose
  // model changed on disk starts with the next run, on the new model.
  std::shared_ptr<pipeline::SessionFeed> feed_;  // its runner, and what the loop feeds it with
  int runnerRun_ = 0, currentRun_ = 0;
  bool pipelineRunning_ = false;
  std::string defaultStudy_, defaultStudyDir_;  // the config's session.study and session.dir
  bool defaultRaw_ = false;                     // and session.raw
  std::string modelDescription_;                // the running config's model, for the timeline
  std::shared_ptr<behavior::Behavior> model_;  // the running run's, for checking a study against
  double cameraFps_ = 30;
  study::SessionVideoSetup video_;  // the current run's `video:` and eye size
  std::optional<FileWatch> modelWatch_;
  // The console's live view, fed by every run's presented frames (the compositor's read-back
  // where it draws on a display's surface); copied only while a page watches.
  std::shared_ptr<console::FrameSlotLiveView> liveView_ = std::make_shared<console::FrameSlotLiveView>(15, 75, args_.liveScale);
  std::unique_ptr<console::ConsoleServer> startConsole();
  TimestampNs watchdogNs_ = watchdogIntervalNs();
  TimestampNs lastPing_ = 0;
};

}  // namespace imp::app
