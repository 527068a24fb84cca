// The benchmark command lines as a user types them, on small inputs: they run, their
// --json reads back as JSON with the figures the README names, and the baselines are
// measured beside our methods on the same input.
#include <gtest/gtest.h>

#include <filesystem>

#include "runtime/core/json.hpp"
#include "tests/run_imp.hpp"

namespace imp::test {
namespace {

json::Json parsed(const Outcome& r) {
  // Progress goes to stderr, which runImp folds in: the JSON is the output's first '{' on.
  const auto at = r.output.find('{');
  EXPECT_NE(at, std::string::npos) << r.output;
  auto j = json::parseJson(at == std::string::npos ? "" : r.output.substr(at), "bench --json");
  EXPECT_TRUE(j) << (j ? "" : j.error().message) << "\n" << r.output;
  return j ? *j : json::Json{};
}

TEST(BenchCli, DetectComparesTheDetectorsOnTheSameFrames) {
  auto r = runImp("bench detect --json --frames 12");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json::Json j = parsed(r);
  for (const char* method : {"apriltag_full", "apriltag_roi", "aruco", "apriltag_full_library_defaults"}) {
    ASSERT_TRUE(j["ms_per_frame"].contains(method)) << method << " " << j.dump();
    EXPECT_GT(j["ms_per_frame"][method].get<double>(), 0) << method;
  }
  EXPECT_EQ(j["images"].get<int>(), 24);  // 12 stereo frames, both eyes
  // Issue 29: no method always first on a cold cache - and the ROI tracker still tracks.
  EXPECT_NE(j["method_order"].get<std::string>().find("rotated"), std::string::npos);
  EXPECT_GE(j["detection_rate"]["apriltag_roi"].get<double>(), 0.9) << j.dump();
  EXPECT_GT(j["eligible_tags"].get<int>(), 0);
  EXPECT_GE(j["detection_rate"]["apriltag_full"].get<double>(), 0.9) << j.dump();
  // The ArUco corner remap: its corners land on the same tags (within a few px at p95).
  EXPECT_LT(j["corner_err_px_p95"]["aruco"].get<double>(), 5.0) << j.dump();
  auto bad = runImp("bench detect --frames 2 --config /nonexistent.yaml");
  EXPECT_EQ(bad.exitCode, 2) << bad.output;
}

TEST(BenchCli, TrackingWritesItsTableAndPlotsAndReadsBackAsJson) {
  const auto out = std::filesystem::temp_directory_path() / ("imp_bench_tracking_" + std::to_string(::getpid()));
  auto r = runImp("bench tracking --json --positions 40 --runs 2 --out " + out.string() + "");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json::Json j = parsed(r);
  EXPECT_EQ(j["poses"].get<int>() % 2, 0) << j.dump();
  EXPECT_GT(j["poses"].get<int>(), 0) << j.dump();
  EXPECT_TRUE(j.contains("ls_bound_trans_mm_at_2m")) << j.dump();
  for (const char* file : {"tracking_bench.csv", "tracking_translation.png", "tracking_rotation.png"})
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  std::filesystem::remove_all(out);
  auto bad = runImp("bench tracking --positions 1");
  EXPECT_EQ(bad.exitCode, 2) << bad.output;
  EXPECT_NE(bad.output.find("positions >= 2"), std::string::npos) << bad.output;
}

// Three rows of the fault matrix that are quick (the whole matrix is in the long tier):
// each must recover, and --only picks rows by name.
TEST(BenchCli, FaultRowsRecoverAndAreSelectedByName) {
  for (const char* row : {"switch_bounce", "corrupt_mjpeg_frame", "fmu_step_crash"}) {
    auto r = runImp(std::string("bench faults --json --only ") + row);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    auto j = json::parseJson(r.output.substr(r.output.find("{\n")), "bench faults --json");
    ASSERT_TRUE(j) << r.output;
    ASSERT_EQ((*j)["faults"].size(), 1u) << j->dump();
    const json::Json& f = (*j)["faults"][0];
    EXPECT_EQ(f["name"].get<std::string>(), row);
    EXPECT_TRUE(f["recovered"].get<bool>()) << f.dump();
    EXPECT_EQ(f["events_lost"].get<int>(), 0) << f.dump();
  }
  auto none = runImp("bench faults --only no_such_fault");
  EXPECT_EQ(none.exitCode, 2) << none.output;
  EXPECT_NE(none.output.find("no fault by that name"), std::string::npos) << none.output;
}

// A short soak with a daemon session beside the loop: sampled in the running loop, the
// session counted every frame, the status client answered, every press delivered.
TEST(BenchCli, SoakWithASessionSamplesTheRunningLoopAndCountsTheSession) {
  auto r = runImp("bench soak --json --session --frames 600 --warmup 100");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  auto j = json::parseJson(r.output.substr(r.output.find('{')), "bench soak --json");
  ASSERT_TRUE(j) << r.output;
  EXPECT_EQ((*j)["frames"].get<int>(), 600);
  EXPECT_GE((*j)["samples"].get<int>(), 6) << j->dump();
  EXPECT_FALSE((*j)["rss_slope_mb_per_100k_frames"].is_null());
  EXPECT_EQ((*j)["events_unaccounted"].get<int>(), 0) << j->dump();
  // The model's events are the soak's presses and the sim rig's own glove events.
  EXPECT_EQ((*j)["events_delivered"].get<int>(), (*j)["events_sent"].get<int>()) << j->dump();
  EXPECT_GE((*j)["events_sent"].get<int>(), (*j)["model_presses"].get<int>()) << j->dump();
  const json::Json& s = (*j)["session"];
  ASSERT_TRUE(s.is_object()) << j->dump();
  EXPECT_EQ(s["session_frames"].get<int>(), 600) << "started before the first frame, stopped after the last";
  EXPECT_GT(s["status_replies"].get<int>(), 0);
  EXPECT_EQ(s["status_errors"].get<int>(), 0);
}

}  // namespace
}  // namespace imp::test
