// The haptic demo and bench as a user runs them: `imp run` on config/sim/haptic-demo.yaml
// runs the haptic loop beside the frame loop, draws the wrench and says so in stats.json;
// a bad `haptics:` section is exit 2 naming the key; `imp bench haptics --json` reads
// back with every figure of the issue and writes the servo period histogram.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <numbers>

#include "runtime/core/geometry_params.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/haptics/haptic_calibration.hpp"
#include "tests/run_imp.hpp"

namespace imp::test {
namespace {

const std::string kDemo = std::string(IMP_TEST_CONFIG_DIR) + "/sim/haptic-demo.yaml";

json::Json jsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  auto j = json::parseJson(text.str(), path.string());
  EXPECT_TRUE(j) << (j ? "" : j.error().message);
  return j ? *j : json::Json{};
}

TEST(HapticsCli, RunTheDemoWithTheHapticLoopBesideTheFrames) {
  const auto out = std::filesystem::temp_directory_path() / ("imp_haptic_demo_" + std::to_string(::getpid()));
  // 3 s: the wrench comes down onto the desk (from 1.5 s) and is pressed into it.
  auto r = runImp("run --config " + kDemo + " --frames 90 --out " + out.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json::Json j = jsonFile(out / "stats.json");
  ASSERT_TRUE(j.contains("haptics")) << j.dump();
  const json::Json& h = j["haptics"];
  EXPECT_EQ(h["time"], "simulated (lockstep)");
  // 90 frames at 30 Hz are 2.97 s of simulated time: a servo tick per millisecond.
  EXPECT_NEAR(h["servo_ticks"].get<double>(), 2967, 2) << h.dump();
  EXPECT_EQ(h["servo_period_us"]["p50"].get<double>(), 1000);
  EXPECT_EQ(h["servo_period_us"]["max"].get<double>(), 1000);
  EXPECT_NEAR(h["physics_hz"].get<double>(), 1000, 1);
  EXPECT_EQ(h["force_limit_violations"].get<int>(), 0);
  EXPECT_GT(h["saturated_ticks"].get<int>(), 0) << "the hand pushed through the desk";
  EXPECT_LE(h["max_penetration_mm"].get<double>(), 2.0);
  EXPECT_EQ(h["stalls"]["servo"].get<int>(), 0);
  EXPECT_GT(h["frames_with_tool"].get<int>(), 60) << "the wrench is drawn once the board is tracked";
  EXPECT_NE(r.output.find("haptics: "), std::string::npos) << r.output;
  std::filesystem::remove_all(out);
}

TEST(HapticsCli, ABadHapticsSectionNamesTheKey) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_haptic_bad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cfg = IMP_TEST_CONFIG_DIR;
  std::ofstream(dir / "bad.yaml") << "rig: !include " << cfg << "/sim/rig.yaml\n"
                                  << "scenario: {pace: fast, head: {keyframes: [{t: 0, position: [0, -0.4, 0.5], look_at: [0, 0, 0]}]}}\n"
                                  << "haptics:\n  scene: " << cfg << "/scenes/wrench-demo.yaml\n"
                                  << "  calibration: " << cfg << "/calibration/sim-haptic.yaml\n"
                                  << "  coupling: {stiffness: 600}\n";
  auto r = runImp("run --config " + (dir / "bad.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:6: haptics.coupling.stiffness: unknown key 'stiffness'"), std::string::npos) << r.output;
  std::filesystem::remove_all(dir);
}

TEST(HapticsCli, BenchHapticsPrintsEveryFigureAsJson) {
  const auto out = std::filesystem::temp_directory_path() / ("imp_bench_haptics_" + std::to_string(::getpid()));
  auto r = runImp("bench haptics --json --duration 2 --stalls 2 --repeats 2 --config " + kDemo + " --out " + out.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto at = r.output.find("{\n");
  ASSERT_NE(at, std::string::npos) << r.output;
  auto j = json::parseJson(r.output.substr(at), "bench haptics --json");
  ASSERT_TRUE(j) << j.error().message << "\n" << r.output;
  for (const char* q : {"p50", "p99", "p999", "max"}) EXPECT_GT((*j)["servo_period_us"][q].get<double>(), 0) << q;
  EXPECT_TRUE((*j)["servo_jitter_us_p999"].is_number());
  // Where long periods come from, and the machine's own floor measured beside the servo.
  for (const char* q : {"p50", "p99", "p999", "max"}) {
    EXPECT_GE((*j)["servo_wake_late_us"][q].get<double>(), 0) << q;
    EXPECT_GT((*j)["servo_tick_us"][q].get<double>(), 0) << q;
    EXPECT_GT((*j)["timer_floor"]["probe_alone"]["period_us"][q].get<double>(), 0) << q;
    EXPECT_GT((*j)["timer_floor"]["servo_alone"]["period_us"][q].get<double>(), 0) << q;
  }
  // Three phases of each, never together: each phase's p99.9 jitter, for the bare timer and the servo.
  EXPECT_EQ((*j)["timer_floor"]["phases"].get<int>(), 3);
  EXPECT_EQ((*j)["timer_floor"]["probe_alone"]["jitter_us_p999"]["each"].size(), 3u);
  EXPECT_EQ((*j)["timer_floor"]["servo_alone"]["jitter_us_p999"]["each"].size(), 3u);
  EXPECT_TRUE((*j)["timer_floor"]["servo_jitter_over_floor"].is_number());
  EXPECT_TRUE((*j)["timer_floor"]["rt_scheduling"].is_boolean());
  EXPECT_TRUE((*j)["penetration_into_virtual_objects_mm"].is_number());
  EXPECT_GT((*j)["physics_step_ms"]["p50"].get<double>(), 0);
  EXPECT_GT((*j)["physics_hz"].get<double>(), 100);
  EXPECT_EQ((*j)["force_limit_violations"].get<int>(), 0) << "clamped to the motors' own rating";
  EXPECT_GT((*j)["force_audit"]["run"]["commands"].get<int>(), 1000);
  EXPECT_TRUE((*j)["rt_scheduling"].is_boolean());
  EXPECT_EQ((*j)["stalls"]["injected"].get<int>(), 2);
  EXPECT_TRUE((*j)["coupling_max_penetration_mm"].is_number());
  EXPECT_LT((*j)["calibration_err_mm"].get<double>(), 1.0);
  EXPECT_LT((*j)["calibration_err_deg"].get<double>(), 0.3);
  EXPECT_TRUE((*j)["targets"].is_object());
  // The randomized run twice: the spread of what swings with the machine.
  const json::Json& repeats = (*j)["repeats"];
  EXPECT_EQ(repeats["runs"].get<int>(), 2);
  for (const char* figure : {"coupling_max_penetration_mm", "unexpected_stalls", "servo_jitter_us_p999"}) {
    ASSERT_EQ(repeats[figure]["each"].size(), 2u) << figure;
    EXPECT_LE(repeats[figure]["min"].get<double>(), repeats[figure]["max"].get<double>()) << figure;
  }
  EXPECT_EQ(repeats["coupling_max_penetration_mm"]["each"][0], (*j)["coupling_max_penetration_mm"]);
  EXPECT_TRUE(std::filesystem::exists(out / "haptics_servo_period.png"));
  std::filesystem::remove_all(out);
}

// Issue 29: the figure counts what the arm was told, not what the clamp said it gave. The
// same rig with motors rated 0.5 N (the rig's max_force_n stays 3.3 N, so the clamp lets
// more through): violations; the demo's own rating: none.
TEST(HapticsCli, BenchHapticsCountsForcesBeyondTheMotorsRating) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_bench_haptics_rated_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cfg = IMP_TEST_CONFIG_DIR;
  std::ofstream(dir / "weak.yaml") << "rig: !include " << cfg << "/sim/rig.yaml\n"
                                   << "board: !include " << cfg << "/boards/hot-mixer-desk.yaml\n"
                                   << "prototype: !include " << cfg << "/prototypes/hot-mixer.yaml\n"
                                   << "scenario: {pace: fast, seed: 11, head: {keyframes: [{t: 0, position: [0.10, -0.34, 0.46], "
                                      "look_at: [0.16, 0.06, 0.04]}]}, haptic: {rated_force_n: 0.5}}\n"
                                   << "tracking: {min_white_black_diff: 20}\n"
                                   << "haptics:\n  scene: " << cfg << "/scenes/wrench-demo.yaml\n"
                                   << "  calibration: " << cfg << "/calibration/sim-haptic.yaml\n";
  auto r = runImp("bench haptics --json --duration 2 --stalls 0 --repeats 1 --config " + (dir / "weak.yaml").string() + " --out " +
                  (dir / "out").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  auto j = json::parseJson(r.output.substr(r.output.find("{\n")), "bench haptics --json");
  ASSERT_TRUE(j) << j.error().message << "\n" << r.output;
  EXPECT_GT((*j)["force_limit_violations"].get<int>(), 0) << (*j)["force_audit"].dump();
  EXPECT_EQ((*j)["force_audit"]["run"]["rating_n"].get<double>(), 0.5);
  EXPECT_FALSE((*j)["targets"]["no_force_limit_violations"].get<bool>());
  std::filesystem::remove_all(dir);
}

// The simulated user samples the jig's 16 reachable corners three times each (0.5 mm
// tip noise) and skips the 4 out of reach; the written transform is scored against the
// arm's true base pose - which only this test reads, from the scenario.
TEST(HapticsCli, CalibrateHapticRecoversTheSimArmsTrueBasePose) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_haptic_calib_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cfg = IMP_TEST_CONFIG_DIR;
  auto r = runImp("calibrate haptic --config " + cfg + "/sim/haptic-calibration.yaml --out " + (dir / "haptic.yaml").string() +
                  " --out-dir " + dir.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("point 1/20: tag 20 corner 0"), std::string::npos) << r.output;
  // The HMD view went to the rig's file display, and a snapshot of each reachable point was kept.
  EXPECT_NE(r.output.find("the HMD view goes to PNG files in " + dir.string() + "/frames"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::is_empty(dir / "frames"));
  for (int point = 1; point <= 16; ++point) {
    char name[32];
    std::snprintf(name, sizeof name, "point_%02d.png", point);
    EXPECT_TRUE(std::filesystem::exists(dir / "guide" / name)) << name;
  }
  EXPECT_NE(r.output.find("tag 24 corner 3: skipped"), std::string::npos) << r.output;
  auto calibration = haptics::loadHapticCalibration((dir / "haptic.yaml").string());
  ASSERT_TRUE(calibration) << calibration.error().message;
  EXPECT_EQ(calibration->points, 16);
  auto scenario = config::loadYaml(cfg + "/sim/scenarios/haptic-calibration.yaml");
  ASSERT_TRUE(scenario);
  auto truth = config::parsePose(*scenario->find("haptic")->find("true_base"));
  ASSERT_TRUE(truth) << truth.error().message;
  const Eigen::Isometry3d error = truth->inverse() * calibration->T_board_base;
  EXPECT_LT(error.translation().norm() * 1e3, 1.0);
  EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle() * 180 / std::numbers::pi, 0.3);
  std::filesystem::remove_all(dir);
}

// A link planted as guide/ under --out-dir is refused, not followed: the snapshots would
// land where it led (issue 30, hostile pass 4, case 23).
TEST(HapticsCli, CalibrateHapticRefusesAFolderLinkAtGuide) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_haptic_calib_link_" + std::to_string(::getpid()));
  const auto outside = dir / "elsewhere";
  std::filesystem::create_directories(outside);
  std::filesystem::create_directory_symlink(outside, dir / "guide");
  auto r = runImp("calibrate haptic --config " + std::string(IMP_TEST_CONFIG_DIR) + "/sim/haptic-calibration.yaml --out " +
                  (dir / "haptic.yaml").string() + " --out-dir " + dir.string());
  EXPECT_NE(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find((dir / "guide").string() + ": is a link"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::is_empty(outside));
  std::filesystem::remove_all(dir);
}

// --no-guide: the console alone names the corners; no camera frame is taken.
TEST(HapticsCli, CalibrateHapticWithoutTheHmdView) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_haptic_calib_console_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto r = runImp("calibrate haptic --no-guide --config " + std::string(IMP_TEST_CONFIG_DIR) +
                  "/sim/haptic-calibration.yaml --out " + (dir / "haptic.yaml").string() + " --out-dir " + dir.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(r.output.find("HMD view"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "guide"));
  EXPECT_TRUE(std::filesystem::exists(dir / "haptic.yaml"));
  std::filesystem::remove_all(dir);
}

// Issue 30: an --out in no folder was told after all 20 points had been sampled. It is a
// usage error before the first point, for the corner calibration and the force-gain step.
TEST(HapticsCli, AnOutputPathThatCannotBeWrittenIsToldBeforeSampling) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_haptic_bad_out_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string missing = "/nonexistent_imp_" + std::to_string(::getpid()) + "/a.yaml";
  for (const std::string step : {"", " --force-gain-kg 0.2"}) {
    auto r = runImp("calibrate haptic --no-guide --config " + std::string(IMP_TEST_CONFIG_DIR) +
                    "/sim/haptic-calibration.yaml --out " + missing + " --out-dir " + dir.string() + step);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find(missing + ": cannot write there: no folder /nonexistent_imp_"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("point 1/"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("force gain:"), std::string::npos) << r.output;
  }
  auto folder = runImp("calibrate haptic --no-guide --config " + std::string(IMP_TEST_CONFIG_DIR) +
                       "/sim/haptic-calibration.yaml --out " + dir.string() + " --out-dir " + dir.string());
  EXPECT_EQ(folder.exitCode, 2) << folder.output;
  EXPECT_NE(folder.output.find("is a folder, a file name expected"), std::string::npos) << folder.output;
  std::filesystem::remove_all(dir);
}

// The force-gain step is reached from the command line and ends in a clear error where
// the load cannot be measured: the sim rig's scripted user moves the stylus off to the
// board's corners, which the holding spring cannot follow within the arm's 3.3 N. The
// step's arithmetic is checked in haptics_force_gain_test, against a simulated grip.
TEST(HapticsCli, ForceGainStepRunsAndSaysWhyItCannotMeasure) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_haptic_gain_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto r = runImp("calibrate haptic --no-guide --config " + std::string(IMP_TEST_CONFIG_DIR) +
                  "/sim/haptic-calibration.yaml --out " + (dir / "gain.yaml").string() + " --out-dir " + dir.string() +
                  " --force-gain-kg 0.2 --timeout 60");
  EXPECT_NE(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("force gain: hands off the grip"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("force gain: holding the grip takes more than the device's 3.3 N"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "gain.yaml"));
  auto both = runImp("calibrate haptic --config x.yaml --out y.yaml --force-gain-kg 0.2 --force-gain-n 2");
  EXPECT_NE(both.exitCode, 0);
  EXPECT_NE(both.output.find("excludes"), std::string::npos) << both.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace imp::test
