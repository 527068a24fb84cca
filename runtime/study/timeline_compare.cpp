#include "runtime/study/timeline_compare.hpp"

#include <cmath>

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

// `imp replay` reads the recorded lines type-checked (session_replay.cpp); these two stay
// total, for a replayed line of another shape.
std::uint64_t seqOf(const json::Json& line) {
  const auto it = line.find("seq");
  return it != line.end() && it->is_number_unsigned() ? it->get<std::uint64_t>() : 0;
}

double timeOf(const json::Json& line) {
  const auto it = line.find("time_s");
  return it != line.end() && it->is_number() ? it->get<double>() : 0.0;
}

// The lines a replay must reproduce, as text, in two streams compared apart: the user's
// events (frames and inputs decide them) and what the session made of them (tasks, errors,
// answers). Their interleaving is not compared: the model steps on its own clock, so a task
// may end a frame before or after the release of the press that ended it.
struct KeyStreams {
  std::vector<Key> events, session;
};

KeyStreams keyLines(const std::vector<json::Json>& lines, std::vector<double>& taskTimes) {
  KeyStreams keys;
  for (const json::Json& l : lines) {
    const std::string kind = str(l, "kind");
    const Key key{"", seqOf(l)};
    if (kind == "user_event") {
      keys.events.push_back({"user_event " + str(l, "control") + " " + str(l, "type"), key.seq});
      continue;
    }
    std::string text;
    if (kind == "task_start") text = "task_start " + str(l, "task");
    else if (kind == "task_end") text = "task_end " + str(l, "task") + " " + str(l, "outcome") + " errors " + str(l, "errors");
    else if (kind == "error") text = "error " + str(l, "task") + " " + str(l, "control");
    else if (kind == "answer") text = "answer " + str(l, "questionnaire") + " " + str(l, "item") + " " + str(l, "value");
    else continue;
    if (kind == "task_end") taskTimes.push_back(timeOf(l));
    keys.session.push_back({text, key.seq});
  }
  return keys;
}

// How many keys agree from the start; the first difference, if any, into `difference`.
std::size_t agreeing(const std::vector<Key>& a, const std::vector<Key>& b, std::string& difference) {
  std::size_t i = 0;
  for (; i < a.size() && i < b.size(); ++i)
    if (a[i].text != b[i].text) break;
  if (i == a.size() && i == b.size()) return i;
  const std::string left = i < a.size() ? a[i].text + " (line " + std::to_string(a[i].seq) + ")" : "(nothing more)";
  const std::string right = i < b.size() ? b[i].text + " (line " + std::to_string(b[i].seq) + ")" : "(nothing more)";
  if (difference.empty()) difference = "recorded " + left + " vs replayed " + right;
  return i;
}

}  // namespace

TimelineComparison compareTimelines(const std::vector<json::Json>& original, const std::vector<json::Json>& replay) {
  TimelineComparison c;
  const KeyStreams a = keyLines(original, c.originalTimes), b = keyLines(replay, c.replayTimes);
  c.compared = agreeing(a.events, b.events, c.firstDifference) + agreeing(a.session, b.session, c.firstDifference);
  c.same = c.firstDifference.empty();
  for (std::size_t k = 0; k < c.originalTimes.size() && k < c.replayTimes.size(); ++k)
    c.maxTaskTimeDiffS = std::max(c.maxTaskTimeDiffS, std::abs(c.originalTimes[k] - c.replayTimes[k]));
  return c;
}

}  // namespace imp::study
