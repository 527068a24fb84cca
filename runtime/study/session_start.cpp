#include "runtime/study/session_start.hpp"

#include <filesystem>

#include "runtime/core/config_files.hpp"
#include "runtime/core/file_write.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/out_path.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/study/session_setup_load.hpp"

namespace imp::study {
namespace {

namespace fs = std::filesystem;

// The study's text with its `prototype:` path made absolute: the kept copy lies in another
// folder, where the relative path named nothing (issue 30: `imp replay` of a session of
// `imp study simulate` failed). The line the YAML reader puts the value on is rewritten;
// a path it cannot find on that line is left as it is.
std::string withAbsolutePrototype(const std::string& studyFile, std::string text) {
  auto root = config::loadYaml(studyFile);
  const ParamNode* node = root ? root->find("prototype") : nullptr;
  auto value = node && node->isScalar() ? node->as<std::string>() : Result<std::string>(std::unexpected(Error{}));
  if (!value || fs::path(*value).is_absolute() || node->line() < 1) return text;
  const std::string absolute = config::absolutePath(config::resolveRelative(studyFile, *value));
  std::size_t start = 0;
  for (int line = 1; line < node->line(); ++line) {
    const std::size_t newline = text.find('\n', start);
    if (newline == std::string::npos) return text;
    start = newline + 1;
  }
  const std::string key = "prototype:";
  if (text.compare(start, key.size(), key) != 0) return text;
  const std::size_t end = std::min(text.find('\n', start), text.size());
  return text.replace(start, end - start, key + " " + json::formatJson(json::Json(absolute), json::Layout::Wire));
}

// STUDY_DIR/study.yaml: the study the sessions in it ran; a different study file for the
// same folder is refused, so a report never mixes two studies.
Status keepStudyFile(const std::string& studyFile, const std::string& studyDir) {
  auto text = config::readTextFile(studyFile);
  if (!text) return std::unexpected(text.error());
  text = withAbsolutePrototype(studyFile, std::move(*text));
  const std::string kept = studyDir + "/study.yaml";
  if (fs::exists(kept)) {
    auto old = config::readTextFile(kept);
    if (old && *old == *text) return {};
    return fail(ErrorCode::InvalidArgument, studyDir + " holds the sessions of another version of the study (" + kept +
                                                " differs from " + studyFile + "): use another session.dir");
  }
  return files::writeAtomically(kept, *text);
}

}  // namespace

Result<StartedSession> startSession(const SessionConfig& c, const std::string& runConfigPath,
                                    const std::string& outDir, const behavior::Behavior* model,
                                    const SessionVideoSetup& video) {
  auto setup = loadSessionSetup(c.studyFile, c.participant, c.group, model);
  if (!setup) return withContext(setup.error(), c.where + ": ");
  // Absolute, so that `imp replay` finds it from any working directory (issue 30).
  setup->runConfig = config::absolutePath(runConfigPath);
  if (!c.model.empty()) setup->model = c.model;
  StartedSession a;
  const fs::path dir = c.studyDir.empty() ? fs::path("studies") / setup->study : fs::path(c.studyDir);
  a.studyDir = (dir.is_absolute() ? dir : fs::path(outDir) / dir).lexically_normal().string();
  a.sessionDir = a.studyDir + "/sessions/" + c.participant;
  if (fs::exists(a.sessionDir + "/timeline.jsonl"))
    return fail(ErrorCode::InvalidArgument, c.where + ": participant '" + c.participant + "' already has a session in " +
                                                a.sessionDir + ": give another id, or move that folder away");
  // Below --out (or below a study folder named elsewhere) no folder is a link followed.
  const bool underOut = files::notUnderOut(dir.string()).empty();
  const fs::path below = (underOut ? dir : fs::path()) / "sessions" / c.participant;
  if (auto s = files::createFoldersNoFollow(underOut ? (outDir.empty() ? "." : outDir) : a.studyDir, below.string()); !s)
    return withContext(s.error(), c.where + ": the session folder: ");
  if (auto s = keepStudyFile(c.studyFile, a.studyDir); !s) return std::unexpected(s.error());
  auto settings = c.video ? std::optional<media::VideoSettings>(video.settings) : std::nullopt;
  a.runner = std::make_shared<SessionRunner>(a.sessionDir, std::move(*setup), c.schedule, settings, video.eyeWidth,
                                             video.eyeHeight);
  // The runner's own recording, not the run's (stages.recordDir): a daemon's session starts
  // and ends while its loop runs on.
  if (c.raw) {
    a.rawDir = a.sessionDir + "/raw";
    a.runner->expectRaw();
  }
  return a;
}

std::string sessionSummaryLine(const StartedSession& a) {
  auto outcome = a.runner->outcome();
  if (!outcome) return "session failed: " + outcome.error().message;
  const json::Json& s = *outcome;
  int success = 0, other = 0;
  for (const auto& t : s.value("tasks", json::Json::array())) (t.value("outcome", "") == "success" ? success : other)++;
  return "session " + s.value("participant", std::string("?")) + " (" + s.value("status", std::string("?")) + "): " +
         std::to_string(success) + " of " + std::to_string(s.value("tasks_total", 0)) + " tasks done, " +
         std::to_string(other) + " timed out or aborted; timeline in " + a.sessionDir + "/timeline.jsonl";
}

}  // namespace imp::study
