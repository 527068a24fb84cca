#pragma once
// A small study folder written the way sessions write it (runtime/study/README.md): per
// session a timeline.jsonl of session_start, task_start/task_end per task, the answers
// and session_end. The results are chosen here and kept, so tests compare the report
// against figures they compute themselves from the same numbers.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace imp::test {

struct FixtureTask {
  std::string task, outcome;
  double timeS;
  int errors;
};

struct FixtureSession {
  std::string id, group;
  std::vector<FixtureTask> tasks;
  std::vector<std::pair<std::string, double>> answers;  // item of questionnaire "sus" -> value
};

inline std::filesystem::path freshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The timeline lines of one session, each with the keys every line has.
inline std::vector<std::string> timelineLines(const FixtureSession& s) {
  std::vector<std::string> lines;
  double t = 0;
  // `after`: seconds after the line before (a task_end lies its time_s after its task_start,
  // as the report checks).
  auto add = [&](const std::string& kind, const std::string& rest, double after = 1.5) {
    t += after;
    lines.push_back("{\"seq\": " + std::to_string(lines.size() + 1) + ", \"t\": " + std::to_string(t) +
                    ", \"mono_ns\": 1000, \"wall\": \"2026-12-16T13:40:00.123Z\", \"kind\": \"" + kind + "\"" + rest +
                    "}");
  };
  add("session_start", ", \"study\": \"oven\", \"participant\": \"" + s.id + "\", \"group\": \"" + s.group +
                           "\", \"prototype\": \"oven\", \"model\": \"oven.fmu\"");
  int index = 0;
  for (const FixtureTask& task : s.tasks) {
    add("task_start", ", \"task\": \"" + task.task + "\", \"index\": " + std::to_string(++index) +
                          ", \"instruction\": \"Set the timer\"");
    add("user_event", ", \"control\": \"knob\", \"type\": \"knob\", \"value\": 30, \"task\": \"" + task.task + "\"",
        task.timeS / 2);
    add("task_end", ", \"task\": \"" + task.task + "\", \"outcome\": \"" + task.outcome + "\", \"time_s\": " +
                        std::to_string(task.timeS) + ", \"errors\": " + std::to_string(task.errors),
        task.timeS - task.timeS / 2);
  }
  for (const auto& [item, value] : s.answers)
    add("answer", ", \"questionnaire\": \"sus\", \"item\": \"" + item + "\", \"value\": " + std::to_string(value));
  add("session_end", ", \"status\": \"complete\"");
  return lines;
}

inline void writeTimeline(const std::filesystem::path& studyDir, const std::string& id,
                          const std::vector<std::string>& lines, const std::string& tail = "") {
  const auto dir = studyDir / "sessions" / id;
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / "timeline.jsonl", std::ios::binary);
  for (const std::string& l : lines) out << l << "\n";
  out << tail;
}

// 3 groups x 3 participants x 2 tasks and a questionnaire of two items. Task t2 of b2
// timed out: it counts for the errors, not for the time.
inline std::vector<FixtureSession> smallStudy() {
  std::vector<FixtureSession> sessions;
  const char* groups[] = {"A", "B", "C"};
  for (int g = 0; g < 3; ++g)
    for (int p = 0; p < 3; ++p) {
      FixtureSession s{std::string(1, static_cast<char>('a' + g)) + std::to_string(p + 1), groups[g], {}, {}};
      s.tasks.push_back({"t1", "success", 30.0 + 10 * g + 2.5 * p + (p == 2 ? g : 0), p + g % 2});
      const bool timeout = g == 1 && p == 1;
      s.tasks.push_back({"t2", timeout ? "timeout" : "success", timeout ? 120.0 : 50.0 + 4 * p - 3 * g, 1 + p % 2});
      s.answers = {{"q1", 3.0 + (p + g) % 3}, {"q2", 5.0 - g + (p == 0 ? 0 : -1)}};
      sessions.push_back(s);
    }
  return sessions;
}

inline void writeStudy(const std::filesystem::path& dir, const std::vector<FixtureSession>& sessions) {
  for (const FixtureSession& s : sessions) writeTimeline(dir, s.id, timelineLines(s));
}

}  // namespace imp::test
