#include "runtime/study/timeline_compare.hpp"

#include <cmath>
#include <fstream>

namespace imp::study {
namespace {

struct Key {
  std::string text;      // what must be equal
  std::uint64_t seq = 0;  // where it is, for the message
};

std::string str(const json::Json& line, const char* key) {
  const auto it = line.find(key);
  if (it == line.end() || it->is_null()) return "-";
  return it->is_string() ? it->get<std::string>() : it->dump();
}

// The lines a replay must reproduce, as text.
std::vector<Key> keyLines(const std::vector<json::Json>& lines, std::vector<double>& taskTimes) {
  std::vector<Key> keys;
  for (const json::Json& l : lines) {
    const std::string kind = str(l, "kind");
    std::string text;
    if (kind == "task_start") text = "task_start " + str(l, "task");
    else if (kind == "task_end") text = "task_end " + str(l, "task") + " " + str(l, "outcome") + " errors " + str(l, "errors");
    else if (kind == "user_event") text = "user_event " + str(l, "control") + " " + str(l, "type");
    else if (kind == "error") text = "error " + str(l, "task") + " " + str(l, "control");
    else if (kind == "answer") text = "answer " + str(l, "questionnaire") + " " + str(l, "item") + " " + str(l, "value");
    else continue;
    if (kind == "task_end") taskTimes.push_back(l.value("time_s", 0.0));
    keys.push_back({text, l.value("seq", std::uint64_t{0})});
  }
  return keys;
}

}  // namespace

Result<TimelineLines> readTimelineLines(const std::string& path) {
  std::ifstream in(path);
  if (!in) return fail(ErrorCode::NotFound, path + ": cannot open the timeline");
  TimelineLines t;
  std::string line, pending;
  int lineNo = 0, pendingNo = 0;
  bool havePending = false;
  // A line is judged once the next one is read: only the very last may be torn.
  while (std::getline(in, line)) {
    ++lineNo;
    if (havePending) {
      auto j = json::parseJson(pending, path + ":" + std::to_string(pendingNo));
      if (!j) return std::unexpected(j.error());
      t.lines.push_back(std::move(*j));
    }
    pending = line, pendingNo = lineNo, havePending = !line.empty();
  }
  if (havePending) {
    auto j = json::parseJson(pending, path + ":" + std::to_string(pendingNo));
    if (j) t.lines.push_back(std::move(*j));
    else t.tornLastLine = true;
  }
  return t;
}

TimelineComparison compareTimelines(const std::vector<json::Json>& original, const std::vector<json::Json>& replay) {
  TimelineComparison c;
  const std::vector<Key> a = keyLines(original, c.originalTimes), b = keyLines(replay, c.replayTimes);
  std::size_t i = 0;
  for (; i < a.size() && i < b.size(); ++i)
    if (a[i].text != b[i].text) break;
  c.compared = i;
  c.same = i == a.size() && i == b.size();
  if (!c.same) {
    const std::string left = i < a.size() ? a[i].text + " (line " + std::to_string(a[i].seq) + ")" : "(nothing more)";
    const std::string right = i < b.size() ? b[i].text + " (line " + std::to_string(b[i].seq) + ")" : "(nothing more)";
    c.firstDifference = "recorded " + left + " vs replayed " + right;
  }
  for (std::size_t k = 0; k < c.originalTimes.size() && k < c.replayTimes.size(); ++k)
    c.maxTaskTimeDiffS = std::max(c.maxTaskTimeDiffS, std::abs(c.originalTimes[k] - c.replayTimes[k]));
  return c;
}

}  // namespace imp::study
