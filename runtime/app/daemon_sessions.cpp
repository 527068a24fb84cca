// The daemon's sessions (docs/service.md): start-session and stop-session - a plain one that
// counts frames and input events into out/sessions/NAME.json, or a study session (issue 16)
// whose runner the frame loop feeds - and the operator's commands to it. Apart from
// daemon_command.cpp, where the pipeline runs: a session starts and ends while it runs on.
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <thread>
#include <utility>

#include "runtime/control/control_server.hpp"
#include "runtime/app/daemon.hpp"
#include "runtime/pipeline/session_feed.hpp"
#include "runtime/study/session_config.hpp"
#include "runtime/study/session_start.hpp"
#include "runtime/core/log.hpp"
#include "runtime/pipeline/run_stats.hpp"

namespace imp::app {
namespace {

// start-session's "raw": true or false, else `byDefault` (the config's session.raw); nullopt
// when it is something else.
std::optional<bool> rawAsked(const json::Json& request, bool byDefault) {
  const auto it = request.find("raw");
  if (it == request.end()) return byDefault;
  if (!it->is_boolean()) return std::nullopt;
  return it->get<bool>();
}

}  // namespace

std::string Daemon::startSession(const json::Json& request) {
  const auto name = json::getString(request, "name");
  if (!name || !study::validParticipantId(*name))
    return errorReply("start-session needs \"name\": 1 to 64 bytes, no '/', no control characters, not starting "
                      "with '.' (it names a file)");
  if (!status_.session.empty()) return errorReply("session '" + status_.session + "' is running; stop it first");
  if (rawAsked(request, false) != false)  // `imp replay` needs a study's timeline to compare
    return errorReply("start-session: \"raw\" records a study session: give \"study\" and \"group\"");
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
    if (!feed_) {
      if (start) {
        const auto name = json::getString(request, "name").value_or(json::getString(request, "participant").value_or(""));
        const bool isStudy = request.contains("study") || request.contains("group") || !defaultStudy_.empty();
        if (!isStudy || !study::validParticipantId(name) || !status_.session.empty()) return startSession(request);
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

// Study sessions (issue 16). The loop feeds the runner of the run it belongs to; the
// control thread only posts to it, and ends it itself only when no loop runs.
void Daemon::feedSessions(pipeline::LoopOptions& options, int run) {
  std::shared_ptr<behavior::Behavior> model = options.behavior;
  auto current = [this, run]() -> std::shared_ptr<pipeline::SessionFeed> {
    std::lock_guard lock(mutex_);
    return feed_ && runnerRun_ <= run ? feed_ : nullptr;
  };
  // The session this frame's onEvents fed gets its camera frame, even where a stop-session
  // let go of it in between (both on the loop's thread).
  auto fed = std::make_shared<std::shared_ptr<pipeline::SessionFeed>>();
  options.hooks.onEvents = [current, model, fed](const pipeline::FrameEvents& f) {
    *fed = current();
    if (*fed) (*fed)->onEvents(f, model.get());
  };
  options.hooks.onPresentedFrame = [current, live = liveView_](const PresentedFrame& f) {
    live->offer(CompositedFrame{f.left, f.right, false, f.captureNs, f.sequence});
    if (auto r = current()) r->onPresented(f);
  };
  options.hooks.onCameraFrame = [fed](const pipeline::CameraFrame& f) {
    if (auto r = std::exchange(*fed, nullptr)) r->onCameraFrame(f);
  };
}

// The request's own "study" and "dir" kept inside the daemon's folders (a session's
// defaults from the config are the operator's, not a client's).
Status Daemon::confineStudyPaths(const json::Json& request, study::SessionConfig& c) const {
  if (request.contains("study")) {
    auto studyFile = confined(c.studyFile, "start-session \"study\"", true);
    if (!studyFile) return std::unexpected(studyFile.error());
    c.studyFile = *studyFile;
  }
  if (request.contains("dir")) {  // written to: relative to --out, as study::startSession takes it
    const std::filesystem::path dir(c.studyDir);
    auto inside = confined(dir.is_absolute() ? c.studyDir : args_.out + "/" + c.studyDir, "start-session \"dir\"", false);
    if (!inside) return std::unexpected(inside.error());
    c.studyDir = *inside;
  }
  return {};
}

// A study session's start from the request and the running run (under the lock: the model,
// the video, whether the model changed on disk since).
Result<Daemon::StudyStart> Daemon::studyStartOf(const json::Json& request, const std::string& participant) {
  StudyStart st;
  study::SessionConfig& c = st.config;
  c.participant = participant;
  c.group = json::getString(request, "group").value_or("");
  c.where = "start-session";
  std::lock_guard lock(mutex_);
  if (feed_) return fail(ErrorCode::InvalidState, "session '" + status_.session + "' is running; stop it first");
  c.studyFile = json::getString(request, "study").value_or(defaultStudy_);
  c.studyDir = json::getString(request, "dir").value_or(defaultStudyDir_);
  const std::optional<bool> raw = rawAsked(request, defaultRaw_);
  if (!raw) return fail(ErrorCode::InvalidArgument, "start-session: \"raw\": expected true or false");
  c.raw = *raw;
  // `imp replay` rebuilds the pipeline from the run config the timeline names: one that
  // load-prototype overrides would replay another prototype.
  if (c.raw && prototypeOverride_)
    return fail(ErrorCode::InvalidArgument, "start-session: raw: the prototype load-prototype gave (" + *prototypeOverride_ +
                                                ") is not the one " + args_.config + " names, so imp replay could not rebuild this " +
                                                "session's pipeline: put it in the config and reload, or start without raw");
  c.model = modelDescription_;
  st.model = model_, st.video = video_;
  st.modelChanged = modelWatch_ && modelWatch_->changed();
  return st;
}

std::string Daemon::startStudySession(const json::Json& request, const std::string& participant) {
  auto st = studyStartOf(request, participant);
  if (!st) return errorReply(st.error().message);
  study::SessionConfig& c = st->config;
  if (c.studyFile.empty()) return errorReply("start-session: no study (give \"study\", or session.study in the config)");
  if (c.group.empty()) return errorReply("start-session with a study needs \"group\"");
  if (auto s = confineStudyPaths(request, c); !s) return errorReply(s.error().message);
  auto a = study::startSession(c, args_.config, args_.out, st->model.get(), st->video);
  if (!a)
    return request.contains("study") ? unreadable(a.error(), c.studyFile, "not a valid study for this session")
                                     : errorReply(a.error().message);
  {
    std::lock_guard lock(mutex_);
    feed_ = std::make_shared<pipeline::SessionFeed>(a->runner, a->rawDir);
    runnerRun_ = st->modelChanged ? currentRun_ + 1 : currentRun_;
    status_.session = participant;
  }
  if (st->modelChanged) {
    log::get("daemon")->info("the model changed on disk: session '{}' starts on it after a reload", participant);
    reload_ = true;
  }
  return okReply({{"session", participant}, {"dir", a->sessionDir}, {"model_reloaded", st->modelChanged}});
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
  study::SessionRunner* r = runner();
  if (r == nullptr) return errorReply(cmd + ": no study session is running");
  if (auto s = r->check(c); !s) return errorReply(s.error().message);
  const std::int64_t mark = r->post(c);
  json::Json reply = {{"queued", cmd}};  // applied at the next frame, on the loop's thread
  if (mark >= 0) reply["mark"] = mark;
  if (auto failing = r->rawFailure()) reply["session_error"] = *failing;  // the session goes on
  return okReply(reply);
}

std::string Daemon::stopStudySession(const std::string& status) {
  std::shared_ptr<study::SessionRunner> runner;
  {
    std::lock_guard lock(mutex_);
    if (feed_) runner = feed_->runner();
  }
  if (!runner) return errorReply("no session is running");
  runner->requestEnd(status);
  for (int i = 0; i < 500 && !(runner->finished() && runner->rawSettled()); ++i) {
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
  feed_.reset();
  status_.session.clear();
  if (!outcome) return errorReply(outcome.error().message);
  json::Json reply = {{"summary", runner->dir() + "/session.json"}, {"tasks", (*outcome)["tasks"]}};
  if (auto failing = runner->rawFailure()) reply["session_error"] = *failing;
  return okReply(reply);
}

}  // namespace imp::app
