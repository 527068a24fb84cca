// The timeline reader (torn last line, malformed lines, tasks not ended) and the report
// of a small synthetic study: its CSVs against figures computed here from the numbers
// the timelines were written with, the box plots decoded, the HTML's session links.
#include "runtime/study/study_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include <nlohmann/json.hpp>

#include "runtime/study/box_plot.hpp"
#include "runtime/study/session_results.hpp"
#include "tests/study_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using namespace imp::study;
using imp::test::FixtureSession;

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool mentions(const std::vector<std::string>& lines, const std::string& what) {
  for (const std::string& l : lines)
    if (l.find(what) != std::string::npos) return true;
  return false;
}

TEST(TimelineReader, ReadsTheResultsOfASession) {
  const auto dir = imp::test::freshDir("imp_study_read");
  const FixtureSession s{"p7", "B", {{"t1", "success", 41.25, 2}, {"t2", "aborted", 12, 0}}, {{"q1", 4}}};
  imp::test::writeTimeline(dir, "p7", imp::test::timelineLines(s));
  std::vector<std::string> warnings;
  auto r = readTimeline((dir / "sessions/p7/timeline.jsonl").string(), warnings);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->id, "p7");
  EXPECT_EQ(r->participant, "p7");
  EXPECT_EQ(r->group, "B");
  ASSERT_EQ(r->tasks.size(), 2u);
  EXPECT_EQ(r->tasks[0].task, "t1");
  EXPECT_EQ(r->tasks[0].index, 1);
  EXPECT_DOUBLE_EQ(r->tasks[0].timeS, 41.25);
  EXPECT_EQ(r->tasks[0].errors, 2);
  EXPECT_EQ(r->tasks[1].outcome, TaskOutcome::Aborted);
  ASSERT_EQ(r->answers.size(), 1u);
  EXPECT_EQ(r->answers[0].item, "q1");
  EXPECT_DOUBLE_EQ(r->answers[0].value, 4);
  EXPECT_EQ(r->endStatus, "complete");
  EXPECT_TRUE(warnings.empty());
  fs::remove_all(dir);
}

TEST(TimelineReader, TornLastLineIsSkippedWithAWarning) {
  const auto dir = imp::test::freshDir("imp_study_torn");
  FixtureSession s{"p1", "A", {{"t1", "success", 20, 0}}, {}};
  auto lines = imp::test::timelineLines(s);
  lines.pop_back();  // killed: no session_end, and the line being written cut short
  imp::test::writeTimeline(dir, "p1", lines, R"({"seq": 9, "t": 30.1, "kind": "user_ev)");
  std::vector<std::string> warnings;
  auto r = readTimeline((dir / "sessions/p1/timeline.jsonl").string(), warnings);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->tasks.size(), 1u);
  EXPECT_FALSE(r->endStatus.has_value());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("timeline.jsonl:" + std::to_string(lines.size() + 1) + ": torn last line"),
            std::string::npos)
      << warnings[0];
  fs::remove_all(dir);
}

TEST(TimelineReader, MalformedMiddleLineIsAnErrorNamingFileAndLine) {
  const auto dir = imp::test::freshDir("imp_study_bad");
  auto lines = imp::test::timelineLines({"p1", "A", {{"t1", "success", 20, 0}}, {}});
  lines[2] = lines[2].substr(0, lines[2].size() / 2);  // a cut line that is not the last
  imp::test::writeTimeline(dir, "p1", lines);
  std::vector<std::string> warnings;
  const std::string path = (dir / "sessions/p1/timeline.jsonl").string();
  auto r = readTimeline(path, warnings);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, imp::ErrorCode::InvalidArgument);
  EXPECT_EQ(r.error().message.rfind(path + ":3: byte ", 0), 0u) << r.error().message;
  // A line that is JSON but not a timeline line names the key.
  lines = imp::test::timelineLines({"p1", "A", {{"t1", "success", 20, 0}}, {}});
  lines[3] = R"({"seq": 4, "kind": "task_end", "task": "t1", "outcome": "success", "errors": 0})";
  imp::test::writeTimeline(dir, "p1", lines);
  r = readTimeline(path, warnings);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, path + ":4: task_end: \"time_s\" missing, a number in [0, 1e6] expected");
  fs::remove_all(dir);
}

// Issue 30: "time_s": 1e200 or an answer of 1e300 made the report's sums of squares
// infinite and Boost.Math threw out of `imp study report`; both are errors naming file and line.
TEST(TimelineReader, NumbersOutOfRangeAreErrorsNamingFileAndLine) {
  const auto dir = imp::test::freshDir("imp_study_range");
  const std::string path = (dir / "sessions/p1/timeline.jsonl").string();
  std::vector<std::string> warnings;
  auto lines = imp::test::timelineLines({"p1", "A", {{"t1", "success", 20, 0}}, {}});
  lines[3] = R"({"seq": 4, "kind": "task_end", "task": "t1", "outcome": "success", "time_s": 1e200, "errors": 0})";
  imp::test::writeTimeline(dir, "p1", lines);
  auto r = readTimeline(path, warnings);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, path + ":4: task_end: \"time_s\" is out of range, a number in [0, 1e6] expected");
  lines = imp::test::timelineLines({"p1", "A", {{"t1", "success", 20, 0}}, {{"q1", 3}}});
  lines[4] = R"({"seq": 5, "kind": "answer", "questionnaire": "sus", "item": "q1", "value": -1e300})";
  imp::test::writeTimeline(dir, "p1", lines);
  r = readTimeline(path, warnings);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind(path + ":5: answer to sus/q1: \"value\" is out of range", 0), 0u)
      << r.error().message;
  fs::remove_all(dir);
}

// Issue 30: a task_end before its task_start was counted (and the start then warned "not
// ended"), and a seq running backwards passed: both are errors naming file and line.
TEST(TimelineReader, AnEndBeforeItsStartAndABackwardsSeqAreErrors) {
  const auto dir = imp::test::freshDir("imp_study_order");
  const std::string path = (dir / "sessions/p1/timeline.jsonl").string();
  std::vector<std::string> warnings;
  auto lines = imp::test::timelineLines({"p1", "A", {{"t1", "success", 20, 0}}, {}});
  std::swap(lines[1], lines[3]);  // task_end on line 2, task_start on line 4
  for (std::size_t i = 0; i < lines.size(); ++i)  // renumbered: only the order of kinds is wrong
    lines[i].replace(0, lines[i].find(','), "{\"seq\": " + std::to_string(i + 1));
  imp::test::writeTimeline(dir, "p1", lines);
  auto r = readTimeline(path, warnings);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, path + ":2: task_end of 't1' before its task_start");
  lines = imp::test::timelineLines({"p1", "A", {{"t1", "success", 20, 0}}, {}});
  std::swap(lines[1], lines[2]);  // seq 3 then 2
  imp::test::writeTimeline(dir, "p1", lines);
  r = readTimeline(path, warnings);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, path + ":3: \"seq\" 2 does not follow 3 of the line before: lines out of order");
  fs::remove_all(dir);
}

TEST(TimelineReader, TasksNotEndedAreReported) {
  const auto dir = imp::test::freshDir("imp_study_missing");
  imp::test::writeTimeline(
      dir, "p1", imp::test::timelineLines({"p1", "A", {{"t1", "success", 20, 0}, {"t2", "success", 30, 1}}, {}}));
  auto lines = imp::test::timelineLines({"p2", "B", {{"t1", "success", 25, 0}, {"t2", "success", 31, 0}}, {}});
  lines.erase(lines.begin() + 6);  // t2's task_end
  lines.pop_back();                // session_end
  imp::test::writeTimeline(dir, "p2", lines);
  imp::test::writeTimeline(dir, "p3", imp::test::timelineLines({"p3", "B", {{"t1", "success", 22, 0}}, {}}));
  auto study = readStudyResults(dir.string());
  ASSERT_TRUE(study) << study.error().message;
  ASSERT_EQ(study->sessions.size(), 3u);
  EXPECT_EQ(study->sessions[1].notEnded, std::vector<std::string>{"t2"});
  EXPECT_TRUE(mentions(study->warnings, "session p2: task 't2' started but not ended"));
  EXPECT_TRUE(mentions(study->warnings, "session p3: task 't2' never started"));
  auto report = analyzeStudy(*study, {}, 0.1);
  ASSERT_EQ(report.tasks.size(), 2u);
  EXPECT_EQ(report.tasks[1].noResult, (std::vector<int>{0, 2}));
  EXPECT_EQ(report.tasks[1].time.groups[1].n, 0u);
  fs::remove_all(dir);
}

// Issue 30: a timeline whose group is not the study's became a fourth ANOVA group. A session
// of another group, of a participant the study does not list for its group, or a
// participant's second session, is left out with a warning naming it.
TEST(StudyReport, SessionsThatAreNotTheStudysAreExcludedByName) {
  const auto dir = imp::test::freshDir("imp_study_strangers");
  imp::test::writeTimeline(dir, "a1", imp::test::timelineLines({"a1", "A", {{"t1", "success", 20, 0}}, {}}));
  imp::test::writeTimeline(dir, "b1", imp::test::timelineLines({"b1", "B", {{"t1", "success", 30, 0}}, {}}));
  imp::test::writeTimeline(dir, "b2", imp::test::timelineLines({"b2", "B", {{"t1", "success", 31, 0}}, {}}));
  imp::test::writeTimeline(dir, "b3", imp::test::timelineLines({"b1", "B", {{"t1", "success", 32, 0}}, {}}));
  imp::test::writeTimeline(dir, "d1", imp::test::timelineLines({"d1", "D", {{"t1", "success", 99, 0}}, {}}));
  auto study = readStudyResults(dir.string());
  ASSERT_TRUE(study) << study.error().message;
  ReportLabels labels;
  labels.groups = {{"A", "real"}, {"B", "virtual"}};
  labels.participants["B"] = {"b1", "b3"};
  const StudyReport report = analyzeStudy(*study, labels, 0.1);
  ASSERT_EQ(report.groups.size(), 2u);
  ASSERT_EQ(report.sessions.size(), 2u);
  EXPECT_EQ(report.sessions[0].id, "a1");
  EXPECT_EQ(report.sessions[1].id, "b1");
  EXPECT_TRUE(mentions(report.warnings, "session d1: group 'D' is not one of the study's (A, B): excluded"));
  EXPECT_TRUE(mentions(report.warnings, "session b2: participant 'b2' is not listed for group B (b1, b3): excluded"));
  EXPECT_TRUE(mentions(report.warnings, "session b3: participant 'b1' already has a session: excluded"));
  ASSERT_EQ(report.tasks.size(), 1u);
  EXPECT_EQ(report.tasks[0].time.groups[1].n, 1u);
  fs::remove_all(dir);
}

// Issue 30 (D5): an answer of 99 on a 0..5 scale, a task and an item the study does not
// have all entered the tables. Off the scale is an error naming file:line; the unknown task
// and item are warnings naming file:line, and their lines are left out.
TEST(TimelineReader, AnswersOffTheScaleAndIdsNotInTheStudyAreCaught) {
  const auto dir = imp::test::freshDir("imp_study_scope");
  const std::string path = (dir / "sessions/p1/timeline.jsonl").string();
  StudyScope scope;
  scope.tasks = std::vector<std::string>{"t1"};
  Questionnaire sus;
  sus.id = "sus";
  sus.items = {{"q1", "easy"}};
  scope.questionnaires = std::vector<Questionnaire>{sus};
  auto lines = imp::test::timelineLines({"p1", "A", {{"t1", "success", 20, 0}, {"t9", "success", 3, 0}},
                                         {{"q1", 4}, {"nosuch", 3}}});
  imp::test::writeTimeline(dir, "p1", lines);
  std::vector<std::string> warnings;
  auto r = readTimeline(path, warnings, scope);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->tasks.size(), 1u);
  EXPECT_EQ(r->tasks[0].task, "t1");
  ASSERT_EQ(r->answers.size(), 1u);
  EXPECT_EQ(r->answers[0].item, "q1");
  EXPECT_TRUE(mentions(warnings, path + ":5: task 't9' is not in the study (t1): left out")) << warnings.size();
  EXPECT_TRUE(mentions(warnings, path + ":7: task 't9' is not in the study"));
  EXPECT_TRUE(mentions(warnings, path + ":9: answer: questionnaire 'sus' has no item 'nosuch': left out"));
  EXPECT_TRUE(r->notEnded.empty());
  lines[7] = R"({"seq": 8, "kind": "answer", "questionnaire": "sus", "item": "q1", "value": 99})";
  imp::test::writeTimeline(dir, "p1", lines);
  r = readTimeline(path, warnings, scope);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, path + ":8: answer: value 99 is outside the scale 0..5 of sus.q1");
  auto unchecked = readTimeline(path, warnings);
  EXPECT_TRUE(unchecked) << "without a study nothing is checked against one";
  fs::remove_all(dir);
}

// Issue 30, hostile pass 3, case 4: a success after 5000 s of a 120 s task, its task_start
// and task_end lines 6.8 s apart on the timeline, was counted without a word. A time past
// the task's limit (by more than a frame's slack) or off the timeline's own clock is a
// warning naming file:line, and the task is left out of the statistics - not "never started".
TEST(TimelineReader, ATaskTimePastItsLimitOrOffTheTimelinesClockIsLeftOut) {
  const auto dir = imp::test::freshDir("imp_study_times");
  StudyScope scope;
  scope.timeLimits["t1"] = 120;
  imp::test::writeTimeline(dir, "p2", imp::test::timelineLines({"p2", "A", {{"t1", "success", 124, 0},
                                                                          {"t2", "success", 30, 0}}, {}}));
  auto lines = imp::test::timelineLines({"p1", "A", {{"t1", "success", 200, 0}, {"t2", "success", 30, 0}}, {}});
  lines[6].replace(lines[6].find("30.000000"), 9, "5000");  // t2's task_end; its t stays 30 s after the start
  imp::test::writeTimeline(dir, "p1", lines);
  auto r = readStudyResults(dir.string(), scope);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->sessions.size(), 2u);
  EXPECT_TRUE(r->sessions[0].tasks.empty());
  ASSERT_EQ(r->sessions[1].tasks.size(), 2u) << "124 s of a 120 s task is within a frame's slack";
  const std::string path = (dir / "sessions/p1/timeline.jsonl").string();
  EXPECT_TRUE(mentions(r->warnings, path + ":4: task 't1': time_s 200 s is beyond the task's time limit of 120 s: "
                                           "left out of the statistics"));
  EXPECT_TRUE(mentions(r->warnings, path + ":7: task 't2': time_s 5000 s disagrees with the timeline's clock: its "
                                           "task_start (line 5, t 204.5 s) is 30 s before this task_end: left out"));
  EXPECT_FALSE(mentions(r->warnings, "never started"));
  EXPECT_FALSE(mentions(r->warnings, "not ended"));
  lines[3].replace(lines[3].find("\"t\": "), 5, "\"t\": \"x\", \"was\": ");
  imp::test::writeTimeline(dir, "p1", lines);
  auto bad = readStudyResults(dir.string(), scope);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, path + ":4: task_end: \"t\" is a string, a number in [0, 1e6] expected");
  fs::remove_all(dir);
}

TEST(TimelineReader, AStudyDirWithoutSessionsIsAnError) {
  const auto dir = imp::test::freshDir("imp_study_none");
  auto r = readStudyResults(dir.string());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, imp::ErrorCode::NotFound);
  EXPECT_NE(r.error().message.find("sessions: no such folder"), std::string::npos) << r.error().message;
  fs::remove_all(dir);
}

// Samples, not interpolations: numpy's np.quantile([1, 2, 3, 4], [0.25, 0.5, 0.75],
// method="nearest") is [2, 3, 3] (R's type 7 would give 1.75, 2.5, 3.25).
TEST(BoxPlot, QuartilesAreSamplesByTheNearestRank) {
  const BoxStats s = boxStats({4, 1, 3, 2});
  EXPECT_DOUBLE_EQ(s.q1, 2);
  EXPECT_DOUBLE_EQ(s.median, 3);
  EXPECT_DOUBLE_EQ(s.q3, 3);
}

TEST(BoxPlot, QuartilesWhiskersAndOutliers) {
  const BoxStats s = boxStats({1, 2, 3, 4, 5, 6, 7, 8, 30});
  EXPECT_DOUBLE_EQ(s.median, 5);
  EXPECT_DOUBLE_EQ(s.q1, 3);  // ranks 2, 4, 6 are whole: R's type 7 and the nearest rank agree
  EXPECT_DOUBLE_EQ(s.q3, 7);
  EXPECT_DOUBLE_EQ(s.whiskerLow, 1);
  EXPECT_DOUBLE_EQ(s.whiskerHigh, 8);  // 30 is beyond 7 + 1.5 * 4
  EXPECT_EQ(s.outliers, std::vector<double>{30});
  EXPECT_DOUBLE_EQ(s.mean, 66.0 / 9);
}

// The synthetic study's numbers per (task, group) and per (item, group), as written.
struct Expected {
  std::map<std::pair<std::string, std::string>, std::vector<double>> time, errors, answers;
};

Expected expectedOf(const std::vector<FixtureSession>& sessions) {
  Expected e;
  for (const FixtureSession& s : sessions) {
    for (const auto& t : s.tasks) {
      e.errors[{t.task, s.group}].push_back(t.errors);
      if (t.outcome == "success") e.time[{t.task, s.group}].push_back(t.timeS);
    }
    for (const auto& [item, value] : s.answers) e.answers[{item, s.group}].push_back(value);
  }
  return e;
}

double meanOf(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

double sdOf(const std::vector<double>& v) {
  double squares = 0;
  for (double x : v) squares += (x - meanOf(v)) * (x - meanOf(v));
  return std::sqrt(squares / static_cast<double>(v.size() - 1));
}

std::vector<std::vector<std::string>> csvRows(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(readAll(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::istringstream fieldsIn(line);
    for (std::string f; std::getline(fieldsIn, f, ',');) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    rows.push_back(fields);
  }
  return rows;
}

class SmallStudyReport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = imp::test::freshDir("imp_study_report");
    sessions_ = imp::test::smallStudy();
    imp::test::writeStudy(dir_, sessions_);
    auto results = readStudyResults(dir_.string());
    ASSERT_TRUE(results) << results.error().message;
    report_ = analyzeStudy(*results, {}, 0.1);
    out_ = dir_ / "report";
    auto s = writeReport(report_, dir_.string(), out_.string());
    ASSERT_TRUE(s) << s.error().message;
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_, out_;
  std::vector<FixtureSession> sessions_;
  StudyReport report_;
};

// A link planted as plots/ under --out is refused, not followed: the PNGs would land where
// it led (issue 30, hostile pass 4, case 18).
TEST_F(SmallStudyReport, RefusesAFolderLinkAtPlots) {
  const fs::path out = dir_ / "linked", outside = dir_ / "elsewhere";
  fs::create_directories(out);
  fs::create_directories(outside);
  fs::create_directory_symlink(outside, out / "plots");
  auto s = writeReport(report_, dir_.string(), out.string());
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find((out / "plots").string() + ": is a link"), std::string::npos) << s.error().message;
  EXPECT_TRUE(fs::is_empty(outside));
}

TEST_F(SmallStudyReport, DescriptivesCsvHoldsTheSessionsFigures) {
  const Expected e = expectedOf(sessions_);
  int checked = 0;
  for (const auto& row : csvRows(out_ / "descriptives.csv")) {
    if (row[0] == "task" || row[2] == "Total") continue;
    const auto& samples = (row[1] == "time_s" ? e.time : e.errors).at({row[0], row[2]});
    EXPECT_EQ(std::stoul(row[3]), samples.size()) << row[0] << " " << row[1] << " " << row[2];
    EXPECT_NEAR(std::stod(row[4]), meanOf(samples), 1e-9);
    EXPECT_NEAR(std::stod(row[5]), sdOf(samples), 1e-9);
    ++checked;
  }
  EXPECT_EQ(checked, 2 * 2 * 3) << "2 tasks x (time, errors) x 3 groups";
  EXPECT_EQ(e.time.at({"t2", "B"}).size(), 2u) << "the timeout does not count for the time";
  EXPECT_EQ(report_.tasks[1].timeouts, (std::vector<int>{0, 1, 0}));
}

TEST_F(SmallStudyReport, AnovaAndTukeyCsvsMatchTheStatistics) {
  const Expected e = expectedOf(sessions_);
  const auto rows = csvRows(out_ / "anova.csv");
  ASSERT_EQ(rows.size(), 1u + 4u);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& m = rows[i][1] == "time_s" ? e.time : e.errors;
    const Anova expected = oneWayAnova({m.at({rows[i][0], "A"}), m.at({rows[i][0], "B"}), m.at({rows[i][0], "C"})});
    EXPECT_NEAR(std::stod(rows[i][2]), expected.ssBetween, 1e-9);
    EXPECT_NEAR(std::stod(rows[i][5]), expected.ssWithin, 1e-9);
    EXPECT_NEAR(std::stod(rows[i][10]), expected.f, 1e-9);
    EXPECT_NEAR(std::stod(rows[i][11]), expected.p, 1e-9);
  }
  EXPECT_GT(std::stod(rows[1][10]), 10) << "t1's groups are 10 s apart";
  const auto tukey = csvRows(out_ / "tukey.csv");
  ASSERT_EQ(tukey.size(), 1u + 4u * 3u) << "3 pairs per ANOVA";
  EXPECT_EQ(tukey[1][2], "A");
  EXPECT_EQ(tukey[1][3], "B");
  const auto& t1 = e.time;
  EXPECT_NEAR(std::stod(tukey[1][4]), meanOf(t1.at({"t1", "A"})) - meanOf(t1.at({"t1", "B"})), 1e-9);
  EXPECT_EQ(tukey[2][10], "yes") << "A vs C in t1: 20 s apart";
}

TEST_F(SmallStudyReport, QuestionnaireAndSessionCsvs) {
  const Expected e = expectedOf(sessions_);
  const auto rows = csvRows(out_ / "questionnaires.csv");
  // per item: all groups (3 + total) and A vs B, A vs C (3 rows each)
  ASSERT_EQ(rows.size(), 1u + 2u * (4u + 6u));
  for (const auto& row : rows) {
    if (row[0] == "questionnaire" || row[3] == "Total") continue;
    const auto& samples = e.answers.at({row[1], row[3]});
    EXPECT_NEAR(std::stod(row[5]), meanOf(samples), 1e-9) << row[1] << " " << row[2] << " " << row[3];
  }
  const auto& q2 = e.answers;
  const Anova ab = oneWayAnova({q2.at({"q2", "A"}), q2.at({"q2", "B"})});
  bool found = false;
  for (const auto& row : rows)
    if (row[1] == "q2" && row[2] == "A vs B" && row[3] == "A") {
      found = true;
      EXPECT_NEAR(std::stod(row[7]), ab.f, 1e-9);
    }
  EXPECT_TRUE(found);
  const auto sessions = csvRows(out_ / "sessions.csv");
  ASSERT_EQ(sessions.size(), 1u + 9u * 2u);
  EXPECT_EQ(sessions[0],
            (std::vector<std::string>{"session", "participant", "group", "task", "outcome", "time_s", "errors"}));
  int timeouts = 0;
  for (const auto& row : sessions) timeouts += row[4] == "timeout";
  EXPECT_EQ(timeouts, 1);
}

TEST_F(SmallStudyReport, PlotsDecodeAndThePageLinksEverySession) {
  for (const char* task : {"t1", "t2"}) {
    const cv::Mat png = cv::imread((out_ / "plots" / ("task_" + std::string(task) + "_time.png")).string());
    ASSERT_FALSE(png.empty()) << task;
    EXPECT_GT(png.cols, 400);
    EXPECT_LT(cv::mean(png)[0], 254.0) << "something is drawn";
  }
  const std::string html = readAll(out_ / "index.html");
  EXPECT_NE(html.find("<img src=\"plots/task_t1_time.png\""), std::string::npos);
  // Every session's timeline is linked; its video only where it was recorded (the fixture's
  // sessions have none, so no link may point at a file that is not there).
  for (const FixtureSession& s : sessions_) {
    EXPECT_NE(html.find("href=\"../sessions/" + s.id + "/timeline.jsonl\""), std::string::npos) << s.id;
    for (const char* file : {"left.webm", "left.avi"})
      EXPECT_EQ(html.find("href=\"../sessions/" + s.id + "/" + file + "\""), std::string::npos) << s.id << file;
  }
  EXPECT_NE(html.find("successful tasks only"), std::string::npos);
  const std::string table = reportTable(report_);
  EXPECT_NE(table.find("Between groups"), std::string::npos);
  EXPECT_NE(table.find("Tukey HSD"), std::string::npos);
}

// Issue 29: Table 5.1 counts errors among the participants who made errors (every Min is
// 1, N below the group's size); `--errors erring` asks for that count, `all` (the default)
// for every ended task. The small study's t1 errors are A {0, 1, 2}, B {1, 2, 3}, C {0, 1, 2}.
TEST(StudyReportErrors, ErringCountsOnlyTheParticipantsWhoMadeErrors) {
  const fs::path dir = imp::test::freshDir("imp_study_report_erring");
  imp::test::writeStudy(dir, imp::test::smallStudy());
  auto results = readStudyResults(dir.string());
  ASSERT_TRUE(results) << results.error().message;
  const StudyReport all = analyzeStudy(*results, {}, 0.1);
  const StudyReport erring = analyzeStudy(*results, {}, 0.1, ErrorCount::Erring);
  const TaskAnalysis& t1 = erring.tasks[0];
  ASSERT_EQ(t1.task.id, "t1");
  const std::vector<std::size_t> erringN{2, 3, 2}, allN{3, 3, 3};
  for (std::size_t g = 0; g < 3; ++g) {
    EXPECT_EQ(t1.erringErrors.groups[g].n, erringN[g]) << g;
    EXPECT_GE(t1.erringErrors.groups[g].min, 1) << g;
    EXPECT_EQ(t1.errors.groups[g].n, allN[g]) << g;
  }
  EXPECT_EQ(t1.errors.groups[0].min, 0);
  EXPECT_NEAR(t1.erringErrors.groups[1].mean, 2.0, 1e-12);
  EXPECT_NEAR(t1.erringErrors.total.mean, 12.0 / 7, 1e-12) << "(1 + 2) + (1 + 2 + 3) + (1 + 2) over 7";
  EXPECT_EQ(&shownErrors(erring, t1), &t1.erringErrors);
  EXPECT_EQ(&shownErrors(all, all.tasks[0]), &all.tasks[0].errors);
  // The JSON has both, and says which its "errors" is.
  const auto j = nlohmann::json::parse(reportJson(erring));
  EXPECT_EQ(j["errors_count"], "erring");
  EXPECT_EQ(j["tasks"][0]["errors"]["groups"][0]["n"], 2);
  EXPECT_EQ(j["tasks"][0]["errors_erring"]["groups"][0]["n"], 2);
  EXPECT_EQ(j["tasks"][0]["errors_all"]["groups"][0]["n"], 3);
  EXPECT_EQ(nlohmann::json::parse(reportJson(all))["errors_count"], "all");
  EXPECT_NE(reportTable(erring).find("errors, the participants who made errors"), std::string::npos);
  // The CSVs name the count they hold.
  ASSERT_TRUE(writeReport(erring, dir.string(), (dir / "report").string()));
  int erringRows = 0, allRows = 0;
  for (const auto& row : csvRows(dir / "report/descriptives.csv")) {
    erringRows += row[1] == "errors_erring";
    allRows += row[1] == "errors";
  }
  EXPECT_EQ(erringRows, 2 * 4) << "2 tasks x (3 groups + total)";
  EXPECT_EQ(allRows, 0);
  fs::remove_all(dir);
}

}  // namespace
