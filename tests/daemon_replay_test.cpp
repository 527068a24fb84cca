// Raw recording in daemon sessions (issue 27, item 4): a study session started over the
// control socket with --raw records its frames and input events into raw/ while the
// daemon's pipeline runs on, and `imp replay` of its folder reproduces its timeline - as it
// does for `imp run` sessions. A session without raw has no raw/, and replay says so.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

#include "runtime/core/json.hpp"
#include "tests/daemon_process.hpp"
#include "tests/run_imp.hpp"
#include "tests/time_scale.hpp"

namespace {

namespace fs = std::filesystem;

// config/sim/scenarios/oven-demo.yaml 4 s later: the session starts while the hand waits,
// so its presses and the knob's turn fall inside the session, not across its start.
constexpr double kDelayS = 4.0, kEndS = 11.0;
constexpr const char* kScenario = R"(pace: realtime
seed: 7
desk_color_rgb: [96, 84, 72]
head:
  keyframes:
    - {t: 0.0, position: [0.00, -0.38, 0.50], look_at: [0.0, 0.05, 0.08]}
    - {t: 11.0, position: [0.02, -0.37, 0.49], look_at: [0.0, 0.05, 0.08]}
hand:
  color_rgb: [40, 170, 70]
  finger_radius: 0.008
  finger_length: 0.075
  palm_radius: 0.028
  pointing: [-0.50, 0.75, -0.40]
  fingertip:
    - {t: 0.0, position: [ 0.100, -0.160, 0.080]}
    - {t: 4.0, position: [ 0.100, -0.160, 0.080]}
    - {t: 4.8, position: [-0.075, -0.005, 0.020]}
    - {t: 5.0, position: [-0.075, -0.005, 0.002]}
    - {t: 5.3, position: [-0.075, -0.005, 0.020]}
    - {t: 6.0, position: [ 0.130, -0.060, 0.030]}
    - {t: 8.6, position: [ 0.130, -0.060, 0.030]}
    - {t: 9.3, position: [-0.030, -0.075, 0.020]}
    - {t: 9.5, position: [-0.030, -0.075, 0.002]}
    - {t: 9.8, position: [-0.030, -0.075, 0.020]}
    - {t: 10.4, position: [ 0.120, -0.150, 0.060]}
switch:
  presses:
    - {at: 5.00, hold: 0.20}
    - {at: 9.50, hold: 0.20}
encoder:
  turns:
    - {at: 6.20, duration: 2.20, counts: 132}
)";

class DaemonReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("imp_daemon_replay_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    daemon_.emplace(dir_);
    const std::string cfg = IMP_TEST_CONFIG_DIR;
    std::ofstream(dir_ / "scenario.yaml") << kScenario;
    std::ofstream(dir_ / "run.yaml") << "rig: !include " << cfg << "/sim/rig-study.yaml\n"
                                     << "board: !include " << cfg << "/boards/hot-mixer-desk.yaml\n"
                                     << "prototype: !include " << cfg << "/prototypes/oven.yaml\n"
                                     << "vision: !include " << cfg << "/vision/green-glove.yaml\n"
                                     << "scenario: !include " << (dir_ / "scenario.yaml").string() << "\n"
                                     << "render: {enabled: false}\n"
                                     // config/sim/oven-study.yaml's: light enough for a shared machine
                                     << "tracking: {family: tag36h11, decimate: 2, threads: 1, min_white_black_diff: 20, "
                                     << "full_frame_every: 15, huber_px: 4, filter: {enabled: false}}\n"
                                     << "session: {study: " << cfg << "/studies/oven-usability.yaml}\n";
  }
  void TearDown() override {
    daemon_.reset();
    fs::remove_all(dir_);
  }
  imp::test::SplitOutcome ctl(const std::string& args) {
    return imp::test::runImpSplit("ctl --socket " + daemon_->socket() + " " + args);
  }
  void expectOk(const std::string& args) {
    auto r = ctl(args);
    EXPECT_EQ(r.exitCode, 0) << args << ": " << r.stdoutText << r.stderrText << daemon_->log();
  }
  fs::path session(const std::string& participant) const {
    return dir_ / "out" / "studies" / "oven-usability" / "sessions" / participant;
  }

  fs::path dir_;
  std::optional<imp::test::DaemonProcess> daemon_;
};

std::vector<imp::json::Json> timeline(const fs::path& file) {
  std::vector<imp::json::Json> lines;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (auto j = imp::json::parseJson(line, file.string())) lines.push_back(*j);
  return lines;
}

std::size_t count(const std::vector<imp::json::Json>& lines, const std::string& kind) {
  return std::count_if(lines.begin(), lines.end(), [&](const auto& l) { return l.value("kind", "") == kind; });
}

TEST_F(DaemonReplay, ARawSessionIsReplayedToItsTimeline) {
  ASSERT_TRUE(daemon_->start()) << daemon_->log();
  // The scenario's clock runs from the first frame, which comes after this (realtime pace:
  // late frames are dropped, not slowed down).
  const auto running = std::chrono::steady_clock::now();
  expectOk("start-session --participant A01 --group A --raw");
  const bool beforePresses = std::chrono::steady_clock::now() - running < std::chrono::duration<double>(kDelayS - 0.5);
  expectOk("next-task");
  expectOk("mark --note \"looks for the start button\"");
  std::this_thread::sleep_until(running + std::chrono::milliseconds(static_cast<int>((kEndS + 0.5) * 1000)));
  auto stopped = ctl("stop-session");
  ASSERT_EQ(stopped.exitCode, 0) << stopped.stderrText << daemon_->log();
  EXPECT_EQ(stopped.stdoutText.find("session_error"), std::string::npos) << stopped.stdoutText;

  const fs::path dir = session("A01");
  ASSERT_TRUE(fs::exists(dir / "raw" / "index.csv")) << daemon_->log();
  ASSERT_TRUE(fs::exists(dir / "raw" / "inputs.csv"));
  const auto original = timeline(dir / "timeline.jsonl");
  ASSERT_FALSE(original.empty());
  // Where the session began before the scenario's presses (a machine slow to start the
  // daemon could begin it later), it saw them: the comparison has events to compare.
  if (beforePresses) {
    EXPECT_GE(count(original, "user_event"), 2u) << "the presses of grill and start";
  }
  EXPECT_EQ(count(original, "task_start"), 1u);

  auto replay = imp::test::runImpSplit("replay " + dir.string() + " --json");
  ASSERT_EQ(replay.exitCode, 0) << replay.stdoutText << replay.stderrText;
  auto result = imp::json::parseJson(replay.stdoutText, "imp replay --json");
  ASSERT_TRUE(result) << replay.stdoutText;
  EXPECT_EQ((*result)["reproduced"], true) << replay.stdoutText;
  EXPECT_GT((*result)["lines_compared"].get<int>(), 0);
  const auto replayed = timeline(dir / "replay" / "sessions" / "A01" / "timeline.jsonl");
  EXPECT_EQ(count(original, "user_event"), count(replayed, "user_event"));
  EXPECT_EQ(count(original, "error"), count(replayed, "error"));
}

TEST_F(DaemonReplay, ASessionWithoutRawHasNoRawFolderAndReplayRefusesIt) {
  ASSERT_TRUE(daemon_->start()) << daemon_->log();
  expectOk("start-session --participant A02 --group A");
  expectOk("next-task");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  expectOk("stop-session");
  const fs::path dir = session("A02");
  ASSERT_TRUE(fs::exists(dir / "timeline.jsonl")) << daemon_->log();
  EXPECT_FALSE(fs::exists(dir / "raw"));
  auto replay = imp::test::runImpSplit("replay " + dir.string());
  EXPECT_EQ(replay.exitCode, 2) << replay.stdoutText << replay.stderrText;
  EXPECT_NE(replay.stderrText.find("recorded without its raw frames"), std::string::npos) << replay.stderrText;
}

}  // namespace
