#pragma once
// The sessions an operator starts and stops while a station's pipeline runs on (the
// daemon's, docs/service.md): start-session and stop-session - a plain one that counts
// frames and input events into OUT/sessions/NAME.json, or a study session (issue 16) whose
// runner the frame loop feeds - and the operator's commands to it (next-task, abort-task,
// mark, edit-mark, answer). The station hands it each run (its model, its session video,
// its loop's hooks to feed) and the counts of its frames; the desk answers the requests in
// the control protocol's two reply shapes. Requests come from the control thread, the feed
// runs on the loop's: every member is safe from either.
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "hal/param_tree.hpp"
#include "runtime/behavior/behavior.hpp"
#include "runtime/core/file_watch.hpp"
#include "runtime/core/json.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/session_feed.hpp"
#include "runtime/study/session_config.hpp"
#include "runtime/study/session_video.hpp"

namespace imp::pipeline {

struct SessionDeskSetup {
  std::string configPath;  // the station's run config: its allowed_roots confine a request's paths
  std::string outDir;      // sessions/ goes under it; a study's "dir" is relative to it
  // Asked for when a study session must start on a model re-exported since the run began.
  std::function<void()> reload;
};

class SessionDesk {
 public:
  explicit SessionDesk(SessionDeskSetup setup) : setup_(std::move(setup)) {}

  // start-session and stop-session; next-task, abort-task, mark, edit-mark and answer.
  std::string start(const json::Json& request);
  std::string stop();
  std::string command(const std::string& cmd, const json::Json& request);
  // The station stopping: the session running ends (its reply, for the log; empty: none).
  std::string close();

  // Each run's config, before its model is read: the session defaults (session.study, dir,
  // raw) and the FMU watched, so that a re-export from here on is news at the next start.
  void readConfig(const ParamNode& config);
  // The prototype load-prototype put in place of the config's (nullopt: the config's).
  void setPrototypeOverride(std::optional<std::string> path);
  // Run `run` starts with `model` and `video`; its loop's hooks are chained to feed the
  // study session whose run it is. endRun: from here no frame feeds a session.
  void beginRun(int run, std::shared_ptr<behavior::Behavior> model, study::SessionVideoSetup video);
  void feed(LoopOptions& options, int run);
  void endRun();
  // The station's counts over its life (across reloads): a plain session's differences.
  void count(std::uint64_t frames, std::uint64_t switchEvents, std::uint64_t knobEvents);

  std::string session() const;  // the running session's name; empty: none
  bool studyRunning() const;
  // A status reply's session fields: session, session_error, session_dir, task, study.
  void statusFields(json::Json& fields) const;

 private:
  struct StudyStart {
    study::SessionConfig config;
    std::shared_ptr<behavior::Behavior> model;
    study::SessionVideoSetup video;
    bool modelChanged = false;
  };
  std::string startPlain(const json::Json& request);
  std::string stopPlain(const std::string& ending);
  Result<StudyStart> studyStartOf(const json::Json& request, const std::string& participant);
  std::string startStudy(const json::Json& request, const std::string& participant);
  Status confineStudyPaths(const json::Json& request, study::SessionConfig& c) const;
  std::string stopStudy(const std::string& status);
  void watchModel(const std::string& fmuPath);
  // The study session's runner (null: none); with mutex_ held.
  study::SessionRunner* runner() const { return feed_ ? feed_->runner().get() : nullptr; }

  SessionDeskSetup setup_;
  mutable std::mutex mutex_;
  std::string session_;  // plain or study
  struct Counts {
    std::uint64_t frames = 0, switchEvents = 0, knobEvents = 0;
  } counts_, sessionStart_;
  TimestampNs sessionStartNs_ = 0;
  // The study session, fed by the loop of run `runnerRun_` on: a session whose model changed
  // on disk starts with the next run, on the new model.
  std::shared_ptr<SessionFeed> feed_;
  int runnerRun_ = 0, currentRun_ = 0;
  bool pipelineRunning_ = false;
  std::string defaultStudy_, defaultStudyDir_;  // the config's session.study and session.dir
  bool defaultRaw_ = false;                     // and session.raw
  std::string modelDescription_;                // the running config's model, for the timeline
  std::shared_ptr<behavior::Behavior> model_;  // the running run's, for checking a study against
  study::SessionVideoSetup video_;             // the current run's `video:` and eye size
  std::optional<std::string> prototypeOverride_;
  std::optional<FileWatch> modelWatch_;
};

}  // namespace imp::pipeline
