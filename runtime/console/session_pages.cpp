#include "runtime/console/session_pages.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

namespace imp::console {
namespace fs = std::filesystem;
namespace {

bool plainName(const std::string& s) {
  if (s.empty() || s.size() > 64 || s[0] == '.') return false;
  return std::none_of(s.begin(), s.end(), [](char c) { return c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20; });
}

Result<fs::path> sessionDir(const std::string& outDir, const std::string& study, const std::string& participant) {
  if (!plainName(study)) return fail(ErrorCode::InvalidArgument, "\"study\": not a study's name");
  if (!plainName(participant)) return fail(ErrorCode::InvalidArgument, "\"participant\": not a participant id");
  const fs::path dir = fs::path(outDir) / "studies" / study / "sessions" / participant;
  std::error_code ec;
  // symlink_status: a link planted in --out is not followed to what the daemon may read.
  if (!fs::is_regular_file(fs::symlink_status(dir / "timeline.jsonl", ec)))
    return fail(ErrorCode::NotFound, "\"participant\": no session of '" + participant + "' in study '" + study + "'");
  return dir;
}

bool browserVideo(const fs::path& file) { return videoMimeType(file.string()) != nullptr; }

const std::set<std::string, std::less<>> kListed = {"session_start", "task_start", "task_end", "error", "mark",
                                                    "mark_note", "answer", "session_end"};

}  // namespace

const char* videoMimeType(const std::string& file) {
  const fs::path ext = fs::path(file).extension();
  return ext == ".webm" ? "video/webm" : ext == ".mp4" ? "video/mp4" : nullptr;
}

json::Json listSessions(const std::string& outDir) {
  std::vector<std::pair<fs::file_time_type, json::Json>> found;
  std::error_code ec;
  for (const auto& study : fs::directory_iterator(fs::path(outDir) / "studies", ec)) {
    std::error_code inner;
    for (const auto& s : fs::directory_iterator(study.path() / "sessions", inner)) {
      std::error_code t;
      const auto when = fs::last_write_time(s.path() / "timeline.jsonl", t);
      if (t) continue;
      found.push_back({when, {{"study", study.path().filename().string()}, {"participant", s.path().filename().string()}}});
      if (found.size() >= 1000) break;
    }
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  json::Json out = json::Json::array();
  for (auto& [when, j] : found) out.push_back(std::move(j));
  return out;
}

Result<json::Json> sessionPage(const std::string& outDir, const std::string& study, const std::string& participant) {
  auto dir = sessionDir(outDir, study, participant);
  if (!dir) return std::unexpected(dir.error());
  json::Json events = json::Json::array(), videos = json::Json::array();
  std::ifstream in(*dir / "timeline.jsonl");
  for (std::string line; std::getline(in, line);) {
    auto j = json::parseJson(line, "timeline");
    if (!j || !j->is_object()) continue;  // a torn last line
    if (kListed.count(json::getString(*j, "kind").value_or(""))) events.push_back(std::move(*j));
  }
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(*dir, ec))
    if (browserVideo(f.path())) videos.push_back(f.path().filename().string());
  return json::Json{{"study", study}, {"participant", participant}, {"events", events}, {"videos", videos}};
}

Result<std::string> sessionVideo(const std::string& outDir, const std::string& study, const std::string& participant,
                                 const std::string& file) {
  auto dir = sessionDir(outDir, study, participant);
  if (!dir) return std::unexpected(dir.error());
  if (!plainName(file) || !browserVideo(file))
    return fail(ErrorCode::InvalidArgument, "\"file\": not a WebM or MP4 video of the session");
  std::error_code ec;
  // Not through a link (issue 30, second pass: left.webm linked to a 0600 file served it to
  // any observer); the route opens it with O_NOFOLLOW too, so a link put there meanwhile fails.
  if (!fs::is_regular_file(fs::symlink_status(*dir / file, ec)))
    return fail(ErrorCode::NotFound, "\"file\": no such video in the session");
  return (*dir / file).string();
}

}  // namespace imp::console
