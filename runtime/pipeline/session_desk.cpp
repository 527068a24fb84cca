#include "runtime/pipeline/session_desk.hpp"

#include <chrono>
#include <filesystem>
#include <thread>
#include <utility>

#include "runtime/control/control_server.hpp"
#include "runtime/core/allowed_roots.hpp"
#include "runtime/core/behavior_config.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/core/log.hpp"
#include "runtime/core/out_path.hpp"
#include "runtime/pipeline/run_stats.hpp"
#include "runtime/study/session_start.hpp"

namespace imp::pipeline {
namespace {

using control::errorReply;
using control::okReply;

// start-session's "raw": true or false, else `byDefault` (the config's session.raw); nullopt
// when it is something else.
std::optional<bool> rawAsked(const json::Json& request, bool byDefault) {
  const auto it = request.find("raw");
  if (it == request.end()) return byDefault;
  if (!it->is_boolean()) return std::nullopt;
  return it->get<bool>();
}

}  // namespace

std::string SessionDesk::start(const json::Json& request) {
  std::unique_lock lock(mutex_);
  if (feed_ || !session_.empty()) return errorReply("session '" + session_ + "' is running; stop it first");
  const auto name = json::getString(request, "name").value_or(json::getString(request, "participant").value_or(""));
  const bool isStudy = request.contains("study") || request.contains("group") || !defaultStudy_.empty();
  if (!isStudy || !study::validParticipantId(name)) return startPlain(request);
  lock.unlock();  // a study session reads files: never with the loop's lock held
  return startStudy(request, name);
}

std::string SessionDesk::stop() {
  {
    std::lock_guard lock(mutex_);
    if (!feed_) return session_.empty() ? errorReply("no session is running") : stopPlain("");
  }
  return stopStudy("stopped");
}

std::string SessionDesk::close() {
  {
    std::lock_guard lock(mutex_);
    if (!feed_) return session_.empty() ? "" : stopPlain("the daemon stopped");
  }
  return stopStudy("stopped");
}

// With the lock held.
std::string SessionDesk::startPlain(const json::Json& request) {
  const auto name = json::getString(request, "name");
  if (!name || !study::validParticipantId(*name))
    return errorReply("start-session needs \"name\": 1 to 64 bytes, no '/', no control characters, not starting "
                      "with '.' (it names a file)");
  if (rawAsked(request, false) != false)  // `imp replay` needs a study's timeline to compare
    return errorReply("start-session: \"raw\" records a study session: give \"study\" and \"group\"");
  // A participant's results are never written over (issue 30: a second p1 replaced p1.json).
  std::error_code ec;
  if (const std::string kept = setup_.outDir + "/sessions/" + *name + ".json"; std::filesystem::exists(kept, ec))
    return errorReply("participant '" + *name + "' already has a session in " + kept +
                      ": give another id, or move that file away");
  session_ = *name;
  sessionStart_ = counts_;
  sessionStartNs_ = monotonicNowNs();
  return okReply({{"session", *name}});
}

// With the lock held. `ending` says why it ended when not by stop-session.
std::string SessionDesk::stopPlain(const std::string& ending) {
  const std::string dir = setup_.outDir + "/sessions";
  // Not through a link planted as sessions/ (issue 30, hostile pass 4, the same gap as case 18).
  if (auto s = files::createFoldersNoFollow(setup_.outDir, "sessions"); !s) return errorReply(s.error().message);
  std::error_code ec;
  json::Json summary = {{"session", session_},
                        {"duration_s", json::fixed(nsToSeconds(monotonicNowNs() - sessionStartNs_), 3)},
                        {"frames", counts_.frames - sessionStart_.frames},
                        {"switch_events", counts_.switchEvents - sessionStart_.switchEvents},
                        {"knob_events", counts_.knobEvents - sessionStart_.knobEvents}};
  if (!ending.empty()) summary["ended"] = ending;
  // Checked at start-session too; a file put there since is kept and this one numbered.
  std::string path = dir + "/" + session_ + ".json";
  for (int n = 2; std::filesystem::exists(path, ec); ++n) path = dir + "/" + session_ + "." + std::to_string(n) + ".json";
  if (auto s = writeTextFile(path, json::formatJson(summary) + "\n"); !s) return errorReply(s.error().message);
  session_.clear();
  return okReply({{"summary", path}});
}

// The loop feeds the runner of the run it belongs to; the control thread only posts to it,
// and ends it itself only when no loop runs.
void SessionDesk::feed(LoopOptions& options, int run) {
  std::shared_ptr<behavior::Behavior> model = options.behavior;
  auto current = [this, run]() -> std::shared_ptr<SessionFeed> {
    std::lock_guard lock(mutex_);
    return feed_ && runnerRun_ <= run ? feed_ : nullptr;
  };
  // The session this frame's onEvents fed gets its camera frame, even where a stop-session
  // let go of it in between (both on the loop's thread).
  auto fed = std::make_shared<std::shared_ptr<SessionFeed>>();
  options.hooks.onEvents = [current, model, fed, before = options.hooks.onEvents](const FrameEvents& f) {
    if (before) before(f);
    *fed = current();
    if (*fed) (*fed)->onEvents(f, model.get());
  };
  options.hooks.onPresentedFrame = [current, before = options.hooks.onPresentedFrame](const PresentedFrame& f) {
    if (before) before(f);
    if (auto r = current()) r->onPresented(f);
  };
  options.hooks.onCameraFrame = [fed, before = options.hooks.onCameraFrame](const CameraFrame& f) {
    if (before) before(f);
    if (auto r = std::exchange(*fed, nullptr)) r->onCameraFrame(f);
  };
}

// The request's own "study" and "dir" kept inside the station's folders (a session's
// defaults from the config are the operator's, not a client's).
Status SessionDesk::confineStudyPaths(const json::Json& request, study::SessionConfig& c) const {
  const auto confined = [this](const std::string& path, std::string_view what, bool mustExist) {
    return config::confineToConfigRoots(path, setup_.configPath, setup_.outDir, what, mustExist);
  };
  if (request.contains("study")) {
    auto studyFile = confined(c.studyFile, "start-session \"study\"", true);
    if (!studyFile) return std::unexpected(studyFile.error());
    c.studyFile = *studyFile;
  }
  if (request.contains("dir")) {  // written to: relative to the out folder, as study::startSession takes it
    const std::filesystem::path dir(c.studyDir);
    auto inside = confined(dir.is_absolute() ? c.studyDir : setup_.outDir + "/" + c.studyDir, "start-session \"dir\"", false);
    if (!inside) return std::unexpected(inside.error());
    c.studyDir = *inside;
  }
  return {};
}

// A study session's start from the request and the running run (under the lock: the model,
// the video, whether the model changed on disk since).
Result<SessionDesk::StudyStart> SessionDesk::studyStartOf(const json::Json& request, const std::string& participant) {
  StudyStart st;
  study::SessionConfig& c = st.config;
  c.participant = participant;
  c.group = json::getString(request, "group").value_or("");
  c.where = "start-session";
  std::lock_guard lock(mutex_);
  if (feed_ || !session_.empty()) return fail(ErrorCode::InvalidState, "session '" + session_ + "' is running; stop it first");
  c.studyFile = json::getString(request, "study").value_or(defaultStudy_);
  c.studyDir = json::getString(request, "dir").value_or(defaultStudyDir_);
  const std::optional<bool> raw = rawAsked(request, defaultRaw_);
  if (!raw) return fail(ErrorCode::InvalidArgument, "start-session: \"raw\": expected true or false");
  c.raw = *raw;
  // `imp replay` rebuilds the pipeline from the run config the timeline names: one that
  // load-prototype overrides would replay another prototype.
  if (c.raw && prototypeOverride_)
    return fail(ErrorCode::InvalidArgument, "start-session: raw: the prototype load-prototype gave (" + *prototypeOverride_ +
                                                ") is not the one " + setup_.configPath + " names, so imp replay could not " +
                                                "rebuild this session's pipeline: put it in the config and reload, or start without raw");
  c.model = modelDescription_;
  st.model = model_, st.video = video_;
  st.modelChanged = modelWatch_ && modelWatch_->changed();
  return st;
}

std::string SessionDesk::startStudy(const json::Json& request, const std::string& participant) {
  auto st = studyStartOf(request, participant);
  if (!st) return errorReply(st.error().message);
  study::SessionConfig& c = st->config;
  if (c.studyFile.empty()) return errorReply("start-session: no study (give \"study\", or session.study in the config)");
  if (c.group.empty()) return errorReply("start-session with a study needs \"group\"");
  if (auto s = confineStudyPaths(request, c); !s) return errorReply(s.error().message);
  auto a = study::startSession(c, setup_.configPath, setup_.outDir, st->model.get(), st->video);
  if (!a)
    return request.contains("study") ? control::unreadableReply(a.error(), c.studyFile, "not a valid study for this session")
                                     : errorReply(a.error().message);
  {
    std::lock_guard lock(mutex_);
    feed_ = std::make_shared<SessionFeed>(a->runner, a->rawDir);
    runnerRun_ = st->modelChanged ? currentRun_ + 1 : currentRun_;
    session_ = participant;
  }
  if (st->modelChanged) {
    log::get("daemon")->info("the model changed on disk: session '{}' starts on it after a reload", participant);
    if (setup_.reload) setup_.reload();
  }
  return okReply({{"session", participant}, {"dir", a->sessionDir}, {"model_reloaded", st->modelChanged}});
}

std::string SessionDesk::stopStudy(const std::string& status) {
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
  session_.clear();
  if (!outcome) return errorReply(outcome.error().message);
  json::Json reply = {{"summary", runner->dir() + "/session.json"}, {"tasks", (*outcome)["tasks"]}};
  if (auto failing = runner->rawFailure()) reply["session_error"] = *failing;
  return okReply(reply);
}

std::string SessionDesk::command(const std::string& cmd, const json::Json& request) {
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

void SessionDesk::readConfig(const ParamNode& config) {
  std::string fmu;
  if (auto section = config.atPath({"prototype", "behavior"}); section)
    if (auto b = behavior::parseBehaviorConfig(**section); b && b->kind == "fmu") fmu = b->fmuPath;
  std::lock_guard lock(mutex_);
  if (const ParamNode* session = config.find("session")) {
    if (auto f = session->get<std::string>("study"); f) defaultStudy_ = config::resolveRelative(session->file(), *f);
    if (auto d = session->get<std::string>("dir"); d) defaultStudyDir_ = *d;
    defaultRaw_ = session->getOr<bool>("raw", false).value_or(false);
  }
  modelDescription_ = study::modelOf(config);
  watchModel(fmu);
}

// The FMU the config runs, watched from before it is loaded; with the lock held.
void SessionDesk::watchModel(const std::string& fmuPath) {
  if (fmuPath.empty()) return modelWatch_.reset();
  if (modelWatch_ && modelWatch_->path() == std::filesystem::absolute(fmuPath).string()) {
    modelWatch_->changed();  // drained: this run loads what is on disk now
    return;
  }
  auto watch = FileWatch::watch(fmuPath);
  if (!watch) log::get("daemon")->warn("{} (a re-exported model is then picked up by reload only)", watch.error().message);
  if (watch) modelWatch_.emplace(std::move(*watch));
  else modelWatch_.reset();
}

void SessionDesk::setPrototypeOverride(std::optional<std::string> path) {
  std::lock_guard lock(mutex_);
  prototypeOverride_ = std::move(path);
}

void SessionDesk::beginRun(int run, std::shared_ptr<behavior::Behavior> model, study::SessionVideoSetup video) {
  std::lock_guard lock(mutex_);
  model_ = std::move(model);
  video_ = std::move(video);
  currentRun_ = run;
  pipelineRunning_ = true;
}

void SessionDesk::endRun() {
  std::lock_guard lock(mutex_);
  pipelineRunning_ = false;
  model_.reset();
}

void SessionDesk::count(std::uint64_t frames, std::uint64_t switchEvents, std::uint64_t knobEvents) {
  std::lock_guard lock(mutex_);
  counts_ = {frames, switchEvents, knobEvents};
}

std::string SessionDesk::session() const {
  std::lock_guard lock(mutex_);
  return session_;
}

bool SessionDesk::studyRunning() const {
  std::lock_guard lock(mutex_);
  return feed_ != nullptr;
}

void SessionDesk::statusFields(json::Json& fields) const {
  std::lock_guard lock(mutex_);
  fields["session"] = session_.empty() ? json::Json(nullptr) : json::Json(session_);
  const study::SessionRunner* r = runner();
  if (r != nullptr) {
    if (auto failing = r->writeFailure()) fields["session_error"] = "the timeline is losing lines: " + *failing;
    else if (auto raw = r->rawFailure()) fields["session_error"] = *raw;
  }
  fields["session_dir"] = r ? json::Json(r->dir()) : json::Json(nullptr);
  fields["task"] = r ? r->progressJson() : json::Json(nullptr);
  fields["study"] = r ? json::Json(r->studyFile()) : defaultStudy_.empty() ? json::Json(nullptr) : json::Json(defaultStudy_);
}

}  // namespace imp::pipeline
