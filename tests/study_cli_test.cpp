// `imp study report` as a user runs it: the files of the report, --json, the exit codes
// of bad input (2, naming file and line) and of an unwritable --out (1).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/run_imp.hpp"
#include "tests/study_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using imp::test::runImp;

TEST(StudyCli, ReportWritesTheFilesAndPrintsJson) {
  const auto dir = imp::test::freshDir("imp_study_cli");
  imp::test::writeStudy(dir, imp::test::smallStudy());
  const auto out = dir / "elsewhere";
  auto r = runImp("study report " + dir.string() + " --alpha 0.05 --json --out " + out.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* f : {"index.html", "descriptives.csv", "anova.csv", "tukey.csv", "questionnaires.csv",
                        "sessions.csv", "plots/task_t1_time.png", "plots/task_t2_time.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto j = nlohmann::json::parse(r.output, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.output;
  EXPECT_EQ(j["alpha"], 0.05);
  ASSERT_EQ(j["tasks"].size(), 2u);
  EXPECT_EQ(j["tasks"][0]["id"], "t1");
  EXPECT_EQ(j["tasks"][0]["time"]["anova"]["df_within"], 6);
  EXPECT_EQ(j["tasks"][0]["time"]["anova"]["significant"], true) << "t1's groups are 10 s apart";
  EXPECT_EQ(j["sessions"].size(), 9u);
  // The default --out is STUDY_DIR/report, the human table on stdout.
  auto human = runImp("study report " + dir.string());
  ASSERT_EQ(human.exitCode, 0) << human.output;
  EXPECT_TRUE(fs::exists(dir / "report/index.html"));
  EXPECT_NE(human.output.find("Between groups"), std::string::npos) << human.output;
  fs::remove_all(dir);
}

// Issue 29: --errors erring is Table 5.1's count (every Min at least 1); a count it does not
// know is a usage error naming the choices.
TEST(StudyCli, ReportErrorsErringIsTableFiveOnesCount) {
  const auto dir = imp::test::freshDir("imp_study_cli_erring");
  imp::test::writeStudy(dir, imp::test::smallStudy());
  auto r = runImp("study report " + dir.string() + " --errors erring --json");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.output;
  EXPECT_EQ(j["errors_count"], "erring");
  for (const auto& task : j["tasks"])
    for (const auto& g : task["errors"]["groups"]) EXPECT_GE(g["min"].get<double>(), 1) << task["id"];
  EXPECT_EQ(j["tasks"][0]["errors_all"]["groups"][0]["min"], 0);
  auto bad = runImp("study report " + dir.string() + " --errors some");
  EXPECT_EQ(bad.exitCode, 2) << bad.output;
  EXPECT_NE(bad.output.find("--errors"), std::string::npos) << bad.output;
  fs::remove_all(dir);
}

TEST(StudyCli, BadInputExitsTwoNamingFileAndLine) {
  const auto dir = imp::test::freshDir("imp_study_cli_bad");
  auto lines = imp::test::timelineLines({"p1", "A", {{"t1", "success", 20, 0}}, {}});
  lines[1] = "{\"seq\": 2, \"kind\": ";
  imp::test::writeTimeline(dir, "p1", lines);
  auto r = runImp("study report " + dir.string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("sessions/p1/timeline.jsonl:2: byte "), std::string::npos) << r.output;
  auto missing = runImp("study report " + (dir / "absent").string());
  EXPECT_EQ(missing.exitCode, 2) << missing.output;
  EXPECT_NE(missing.output.find("absent/sessions: no such folder"), std::string::npos) << missing.output;
  EXPECT_EQ(runImp("study report " + dir.string() + " --alpha 2").exitCode, 2);
  EXPECT_EQ(runImp("study").exitCode, 2) << "a study subcommand is required";
  fs::remove_all(dir);
}

// Issue 30 (D5): the report reads the timelines against STUDY_DIR/study.yaml - an answer off
// its scale exits 2 naming file:line, a task or item the study lacks is a warning and is
// left out of the tables.
TEST(StudyCli, ReportChecksTheTimelinesAgainstTheStudyFile) {
  const auto dir = imp::test::freshDir("imp_study_cli_scope");
  std::ofstream(dir / "study.yaml") << "study: s\ntasks:\n  - {id: t1, title: One}\n"
                                       "questionnaires:\n  - id: sus\n    scale: {min: 0, max: 5}\n"
                                       "    items:\n      - {id: q1, text: Easy}\n";
  auto lines = imp::test::timelineLines({"p1", "A", {{"t1", "success", 20, 0}, {"t9", "success", 3, 0}},
                                         {{"q1", 4}, {"nosuch", 3}}});
  imp::test::writeTimeline(dir, "p1", lines);
  auto r = runImp("study report " + dir.string() + " --json");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("timeline.jsonl:5: task 't9' is not in the study (t1)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("timeline.jsonl:9: answer: questionnaire 'sus' has no item 'nosuch'"), std::string::npos);
  std::ifstream csv(dir / "report/questionnaires.csv");
  const std::string text((std::istreambuf_iterator<char>(csv)), {});
  EXPECT_EQ(text.find("nosuch"), std::string::npos) << text;
  EXPECT_NE(text.find("q1"), std::string::npos) << text;
  lines[7] = R"({"seq": 8, "kind": "answer", "questionnaire": "sus", "item": "q1", "value": 99})";
  imp::test::writeTimeline(dir, "p1", lines);
  auto bad = runImp("study report " + dir.string());
  EXPECT_EQ(bad.exitCode, 2) << bad.output;
  EXPECT_NE(bad.output.find("timeline.jsonl:8: answer: value 99 is outside the scale 0..5 of sus.q1"),
            std::string::npos) << bad.output;
  fs::remove_all(dir);
}

// Issue 30, hostile pass 3, case 17: a member of the wrong type on a line `imp replay` reads
// ("t":"3" on an operator line) aborted it with an uncaught type_error. Each exits 2 naming
// timeline.jsonl:LINE and the key, before anything is run.
TEST(StudyCli, ReplayOfAWrongTypedTimelineMemberExitsTwoNamingLineAndKey) {
  const auto dir = imp::test::freshDir("imp_replay_cli_types");
  fs::create_directories(dir / "sessions/p1/raw");
  std::ofstream(dir / "sessions/p1/raw/index.csv") << "frame,t_ns,left,right\n";
  const std::string start = R"({"seq": 1, "t": 0, "kind": "session_start", "participant": "p1", "group": "A", )"
                            R"("run_config": "/nonexistent/run.yaml"})";
  const std::pair<std::string, std::string> cases[] = {
      {R"({"seq": 2, "t": "3", "kind": "operator", "cmd": "next-task"})", ":2: operator: \"t\" is a string"},
      {R"({"seq": 2, "t": 3, "kind": "operator", "cmd": "answer", "value": "4"})", ":2: operator: \"value\" is a string"},
      {R"({"seq": 2, "t": 3, "kind": "operator", "cmd": 1})", ":2: operator: \"cmd\" is a number, a string expected"},
      {R"({"seq": 2, "t": 3, "kind": "operator", "cmd": "mark", "note": 5})", ":2: operator: \"note\" is a number"},
      {R"({"seq": 2, "t": 3, "kind": "operator", "cmd": "edit-mark", "mark": -1})", ":2: operator: \"mark\" is out of range"},
      {R"({"seq": 2, "t": 3, "kind": "task_end", "task": "t1", "time_s": "6.8"})", ":2: task_end: \"time_s\" is a string"},
      {R"({"seq": "2", "t": 3, "kind": "mark"})", ":2: mark: \"seq\" is a string"},
      {R"({"seq": 2, "t": 3, "kind": 5})", ":2: \"kind\" is a number, a string expected"}};
  for (const auto& [line, message] : cases) {
    imp::test::writeTimeline(dir, "p1", {start, line});
    auto r = runImp("replay " + (dir / "sessions/p1").string() + " --fast");
    EXPECT_EQ(r.exitCode, 2) << line << "\n" << r.output;
    EXPECT_NE(r.output.find("sessions/p1/timeline.jsonl" + message), std::string::npos) << line << "\n" << r.output;
  }
  imp::test::writeTimeline(dir, "p1", {R"({"seq": 1, "t": 0, "kind": "session_start", "participant": 7, "group": "A"})"});
  auto r = runImp("replay " + (dir / "sessions/p1").string() + " --fast");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("timeline.jsonl:1: session_start: \"participant\" is a number, a string expected"),
            std::string::npos) << r.output;
  fs::remove_all(dir);
}

// Issue 30, hostile pass 3, case 4: a task_end of 5000 s for a task of 120 s, 6.8 s after its
// task_start on the timeline, entered Table 5.4 without a word. The report warns naming
// file:line and leaves such a task out: past its time limit, or off the timeline's clock.
TEST(StudyCli, ReportLeavesOutATaskTimeTheStudyOrTheTimelineRefutes) {
  const auto dir = imp::test::freshDir("imp_study_cli_times");
  std::ofstream(dir / "study.yaml") << "study: s\ntasks:\n  - {id: t1, title: One, time_limit_s: 120}\n";
  imp::test::writeTimeline(dir, "p1", imp::test::timelineLines({"p1", "A", {{"t1", "success", 20, 0}}, {}}));
  imp::test::writeTimeline(dir, "p2", imp::test::timelineLines({"p2", "A", {{"t1", "success", 25, 0}}, {}}));
  imp::test::writeTimeline(dir, "p3", imp::test::timelineLines({"p3", "A", {{"t1", "success", 5000, 0}}, {}}));
  auto edited = imp::test::timelineLines({"p4", "A", {{"t1", "success", 6.8, 0}}, {}});
  edited[3].replace(edited[3].find("6.800000"), 8, "5.5");  // the clock still says 6.8 s
  imp::test::writeTimeline(dir, "p4", edited);
  auto r = imp::test::runImpSplit("study report " + dir.string() + " --json");
  ASSERT_EQ(r.exitCode, 0) << r.stderrText;
  EXPECT_NE(r.stderrText.find("p3/timeline.jsonl:4: task 't1': time_s 5000 s is beyond the task's time limit of "
                              "120 s: left out of the statistics"),
            std::string::npos) << r.stderrText;
  EXPECT_NE(r.stderrText.find("p4/timeline.jsonl:4: task 't1': time_s 5.5 s disagrees with the timeline's clock"),
            std::string::npos) << r.stderrText;
  const auto j = nlohmann::json::parse(r.stdoutText, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.stdoutText;
  EXPECT_EQ(j["tasks"][0]["time"]["groups"][0]["n"], 2) << j["tasks"][0]["time"].dump();
  EXPECT_DOUBLE_EQ(j["tasks"][0]["time"]["groups"][0]["mean"].get<double>(), 22.5);
  fs::remove_all(dir);
}

TEST(StudyCli, UnwritableOutExitsOne) {
  const auto dir = imp::test::freshDir("imp_study_cli_out");
  imp::test::writeStudy(dir, imp::test::smallStudy());
  std::ofstream(dir / "a_file") << "not a folder";
  auto r = runImp("study report " + dir.string() + " --out " + (dir / "a_file/report").string());
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("cannot create"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
