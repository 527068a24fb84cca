#pragma once
// A study session's start (`imp run` with `session:` or --study, and the daemon's
// start-session): the study file read and checked against the run's product and model,
// the session's folder made (STUDY_DIR/sessions/<participant>), the study file kept as
// STUDY_DIR/study.yaml, and the runner, not yet fed by any loop (pipeline::SessionFeed
// feeds it).
#include <memory>
#include <string>

#include "runtime/behavior/behavior.hpp"
#include "runtime/study/session_config.hpp"
#include "runtime/study/session_runner.hpp"
#include "runtime/study/session_video.hpp"

namespace imp::study {

struct StartedSession {
  std::shared_ptr<SessionRunner> runner;
  std::string studyDir, sessionDir;
  std::string rawDir;  // where raw/ goes; empty: not recorded
};

// `model`: the behaviour the session's tasks are checked against (may be null); `video`:
// how its video is made (when session.video is on); `outDir`: the run's output folder, which
// a relative session.dir is under.
Result<StartedSession> startSession(const SessionConfig& session, const std::string& runConfigPath,
                                    const std::string& outDir, const behavior::Behavior* model,
                                    const SessionVideoSetup& video);

// The one line `imp run` prints of a finished session.
std::string sessionSummaryLine(const StartedSession& session);

}  // namespace imp::study
