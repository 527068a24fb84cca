#pragma once
// A study session attached to a prepared run (`imp run` with `session:` or --study, and
// the daemon's start-session): the study file read and checked against the run's
// product and model, the session's folder made (STUDY_DIR/sessions/<participant>), the
// study file copied to STUDY_DIR/study.yaml, and the runner's hooks chained onto the
// loop's - the run ends when the session does.
#include <memory>
#include <string>

#include "runtime/app/run_setup.hpp"
#include "runtime/app/session_config.hpp"
#include "runtime/app/session_runner.hpp"

namespace imp::app {

struct AttachedSession {
  std::shared_ptr<SessionRunner> runner;
  std::string studyDir, sessionDir;
};

// The session's folder and runner, not yet fed by any loop (the daemon's sessions, which
// start while its loop runs). `model`: the behaviour the session's tasks are checked
// against; `video`: how its video is made (when session.video is on).
Result<AttachedSession> prepareSession(const SessionConfig& session, const std::string& runConfigPath,
                                       const std::string& outDir, const behavior::Behavior* model,
                                       const SessionVideoSetup& video);

// `outDir`: the run's output folder, which a relative session.dir is under.
Result<AttachedSession> attachSession(const SessionConfig& session, const std::string& runConfigPath,
                                      const std::string& outDir, PreparedRun& run);

// The one line `imp run` prints of a finished session.
std::string sessionSummaryLine(const AttachedSession& session);

}  // namespace imp::app
