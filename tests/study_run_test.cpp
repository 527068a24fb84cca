// Study sessions end to end on the simulated rig (issue 16): `imp study simulate` on a
// small study - its sessions, timelines, videos and report - `imp replay` of one of its
// sessions, and a session killed mid-task.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "runtime/core/json.hpp"
#include "runtime/media/video_reader.hpp"
#include "tests/run_imp.hpp"

namespace {

namespace fs = std::filesystem;
using imp::test::runImp;

const std::string kConfig = IMP_TEST_CONFIG_DIR;

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<imp::json::Json> timeline(const fs::path& p, bool allowTornLast = false) {
  std::vector<imp::json::Json> lines;
  std::ifstream in(p);
  std::vector<std::string> text;
  for (std::string l; std::getline(in, l);) text.push_back(l);
  for (std::size_t i = 0; i < text.size(); ++i) {
    auto j = imp::json::parseJson(text[i], p.string());
    if (!j && allowTornLast && i + 1 == text.size()) break;
    EXPECT_TRUE(j.has_value()) << p << ":" << i + 1 << ": " << text[i];
    if (j) lines.push_back(*j);
  }
  return lines;
}

int count(const std::vector<imp::json::Json>& lines, const std::string& kind) {
  int n = 0;
  for (const auto& l : lines) n += l.value("kind", "") == kind;
  return n;
}

// The "frames" of every line of one kind, added up (the dropped_video lines).
int countFrames(const std::vector<imp::json::Json>& lines, const std::string& kind) {
  int n = 0;
  for (const auto& l : lines)
    if (l["kind"] == kind) n += l["frames"].get<int>();
  return n;
}

// Two groups of two, the oven's first task (the quick start) and one question: small
// enough for the default tier, whole enough to make every file of a study.
class StudyRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("imp_study_run_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "study.yaml")
        << "study: oven-mini\n"
        << "prototype: " << fs::relative(kConfig + "/prototypes/oven.yaml", dir_).string() << "\n"
        << "groups: [{id: A, name: real product}, {id: C, name: mixed reality}]\n"
        << "state_labels: {mode: {0: idle, 1: setting, 2: cooking, 3: paused, 4: done}, function: {0: none, 1: microwave}}\n"
        << "tasks:\n"
        << "  - id: t1\n    title: Warm a cup of milk\n    instruction: Warm the milk for one minute at full power.\n"
        << "    reset: [stop, stop]\n"
        << "    success: 'mode == \"cooking\" and function == \"microwave\" and power_w == 1000 and timer >= 45'\n"
        << "    time_limit_s: 60\n    errors: {any_except: [start]}\n"
        << "    script: [{press: start}, {press: start}]\n    slips: [light]\n"
        << "questionnaires:\n  - {id: satisfaction, when: after, scale: {min: 0, max: 5}, items: [{id: easiness, text: Easiness}]}\n"
        << "simulate:\n  participants_per_group: 2\n  seed: 3\n"
        << "  run_config: " << fs::relative(kConfig + "/sim/oven-study.yaml", dir_).string() << "\n"
        << "  skills:\n"
        << "    A: {read_s: [2, 0.3], step_s: [1.0, 0.2], slip_p: 0.0, answers: {easiness: [4, 0.5]}}\n"
        << "    C: {read_s: [2, 0.3], step_s: [1.4, 0.2], slip_p: 0.5, answers: {easiness: [3, 0.5]}}\n";
    // Run from the study's folder with relative paths throughout, and replayed from another
    // (issue 30: the kept study.yaml's relative prototype and the relative run_config of
    // the timeline named nothing from there).
    const fs::path cwd = fs::current_path();
    fs::current_path(dir_);
    simulated_ = runImp("study simulate study.yaml --raw --out S");
    fs::current_path(cwd);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static inline fs::path dir_;
  static inline imp::test::Outcome simulated_;
};

TEST_F(StudyRun, SimulateMakesEverySessionAndTheReport) {
  ASSERT_EQ(simulated_.exitCode, 0) << simulated_.output;
  const fs::path s = dir_ / "S";
  EXPECT_TRUE(fs::exists(s / "study.yaml"));
  for (const char* id : {"A01", "A02", "C01", "C02"}) {
    const fs::path session = s / "sessions" / id;
    const auto lines = timeline(session / "timeline.jsonl");
    ASSERT_FALSE(lines.empty()) << id;
    EXPECT_EQ(lines.front()["kind"], "session_start");
    const std::string model = lines.front().value("model", "");
    EXPECT_TRUE(model.rfind("fmu ", 0) == 0 && model.find("oven.fmu") != std::string::npos) << model;
    EXPECT_EQ(lines.back()["kind"], "session_end");
    EXPECT_EQ(count(lines, "task_start"), 1) << id;
    EXPECT_EQ(count(lines, "answer"), 1) << id;
    EXPECT_GE(count(lines, "user_event"), 2) << id << ": the two presses of start";
    bool success = false;
    for (const auto& l : lines)
      if (l["kind"] == "task_end") success = l["outcome"] == "success";
    EXPECT_TRUE(success) << id << "\n" << readFile(session / "timeline.jsonl");
    auto summary = imp::json::parseJson(readFile(session / "session.json"), "session.json");
    ASSERT_TRUE(summary) << summary.error().message;
    EXPECT_EQ((*summary)["status"], "complete");
    for (const char* eye : {"left.mp4", "right.mp4"}) {  // video.codec's default, h264
      auto video = imp::media::decodeVideo((session / eye).string(), false);
      ASSERT_TRUE(video) << video.error().message;
      EXPECT_EQ(video->codec, "h264");
      EXPECT_GT(video->timesS.size(), 15u) << "a second of video at least";
      EXPECT_EQ(video->timesS.size(), (*summary)["video"]["frames"].get<std::size_t>()) << session / eye;
    }
    const auto& v = (*summary)["video"];
    EXPECT_EQ(v["frames"].get<std::uint64_t>() + v["dropped"].get<std::uint64_t>(), v["presented"].get<std::uint64_t>())
        << "video frames = presented frames - counted drops";
    EXPECT_EQ(static_cast<std::uint64_t>(countFrames(lines, "dropped_video")), v["dropped"].get<std::uint64_t>())
        << "every drop is on the timeline";
  }
  for (const char* f : {"index.html", "descriptives.csv", "anova.csv", "sessions.csv", "plots/task_t1_time.png"})
    EXPECT_TRUE(fs::exists(s / "report" / f)) << f;
  const std::string html = readFile(s / "report" / "index.html");
  EXPECT_NE(html.find("sessions/C02/left.mp4"), std::string::npos);
  EXPECT_NE(html.find("Warm a cup of milk"), std::string::npos);
}

TEST_F(StudyRun, ReplayReproducesASessionsTimeline) {
  ASSERT_EQ(simulated_.exitCode, 0) << simulated_.output;
  const fs::path session = dir_ / "S" / "sessions" / "C01";
  auto r = runImp("replay " + session.string() + " --json");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("\"reproduced\": true"), std::string::npos) << r.output;
  const auto original = timeline(session / "timeline.jsonl");
  const auto replayed = timeline(session / "replay" / "sessions" / "C01" / "timeline.jsonl");
  EXPECT_EQ(count(original, "user_event"), count(replayed, "user_event"));
  EXPECT_EQ(count(original, "error"), count(replayed, "error"));
  EXPECT_TRUE(fs::path(original.front().value("run_config", "")).is_absolute()) << original.front().dump();
}

// SIGKILL 2 s into the session's video: every timeline line written is there and reads
// (but at most a torn last one), and the WebM plays, with no recovery step, to within a
// second of the kill (its clusters reach the disk every 0.5 s).
TEST_F(StudyRun, AKilledSessionLeavesItsTimelineAndAPlayableVideo) {
  ASSERT_EQ(simulated_.exitCode, 0) << simulated_.output;
  const fs::path other = dir_ / "killed";
  const std::string imp = std::string(IMP_BINARY_DIR) + "/runtime/app/imp";
  const std::string sim = (dir_ / "S" / "sim").string(), studyDir = other.string();
  const std::string config = kConfig + "/sim/oven-study.yaml", scenario = sim + "/A01.scenario.yaml",
                    session = sim + "/A01.session.yaml";
  const pid_t child = fork();
  if (child == 0) {
    freopen("/dev/null", "w", stderr);
    execl(imp.c_str(), imp.c_str(), "run", "--config", config.c_str(), "--scenario", scenario.c_str(), "--session",
          session.c_str(), "--pace", "realtime", "--study-dir", studyDir.c_str(), "--out", studyDir.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path tl = other / "sessions" / "A01" / "timeline.jsonl";
  const fs::path webm = other / "sessions" / "A01" / "left.mp4";  // made at the first frame recorded
  bool started = false;
  for (int i = 0; i < 1200 && !started; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    started = fs::exists(webm) && readFile(tl).find("task_start") != std::string::npos;
  }
  ASSERT_TRUE(started) << "the session never started recording";
  std::this_thread::sleep_for(std::chrono::seconds(2));
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  const auto lines = timeline(tl, true);
  EXPECT_EQ(count(lines, "session_start"), 1);
  EXPECT_EQ(count(lines, "task_start"), 1);
  EXPECT_EQ(count(lines, "session_end"), 0) << "it was killed";
  for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(lines[i]["seq"], i + 1);
  auto video = imp::media::decodeVideo(webm.string(), false);
  ASSERT_TRUE(video) << video.error().message;
  ASSERT_FALSE(video->timesS.empty());
  EXPECT_GE(video->timesS.back(), 1.0) << "2 s recorded, at most 1 s lost; " << video->timesS.size() << " frames";
}

// The operator's window: only for a session, and only where a window can open (never on CI).
TEST(StudyPreview, NeedsASessionAndADisplay) {
  auto noSession = runImp("run --preview --frames 1");
  EXPECT_EQ(noSession.exitCode, 2) << noSession.output;
  EXPECT_NE(noSession.output.find("give --study too"), std::string::npos) << noSession.output;
  const fs::path dir = fs::temp_directory_path() / ("imp_preview_" + std::to_string(::getpid()));
  const std::string cmd = "env -u DISPLAY " + std::string(IMP_BINARY_DIR) + "/runtime/app/imp run --preview --frames 1 --config " +
                          kConfig + "/sim/oven-study.yaml --scenario " + kConfig + "/sim/scenarios/oven-demo.yaml --study " +
                          kConfig + "/studies/oven-usability.yaml --participant P1 --group A --out " + dir.string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 2) << out;
  EXPECT_TRUE(out.find("needs a display") != std::string::npos || out.find("no OpenCV highgui") != std::string::npos) << out;
  fs::remove_all(dir);
}

}  // namespace
