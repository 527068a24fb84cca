// The long tier (`ctest --preset long`): the benchmarks' full runs, which take minutes.
// They assert what a run must deliver - every frame, the tracking kept, no event lost -
// never a speed (the figures are the benchmarks' to print, the machines are shared).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "runtime/core/json.hpp"
#include "tests/run_imp.hpp"

namespace imp::test {
namespace {

// Only in the long tier (`ctest --preset long` sets IMP_LONG_TIER): a plain `ctest`, which
// has no label filter, must not start minutes of benchmarks.
class LongTierOnly : public ::testing::Environment {
 public:
  void SetUp() override {
    if (std::getenv("IMP_LONG_TIER") == nullptr) GTEST_SKIP() << "the long tier: ctest --preset long";
  }
};
const auto* const kLongTierOnly = ::testing::AddGlobalTestEnvironment(new LongTierOnly);

json::Json readJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  auto j = json::parseJson(std::string(std::istreambuf_iterator<char>(in), {}), file.string());
  EXPECT_TRUE(j) << (j ? "" : j.error().message);
  return j ? *j : json::Json{};
}

TEST(LongTier, BenchPipelineRunsTenThousandFramesKeepingTheBoard) {
  const auto out = std::filesystem::temp_directory_path() / ("imp_long_pipeline_" + std::to_string(::getpid()));
  auto r = runImp("bench pipeline --frames 10000 --budget-hz 90 --no-render --json --out " + out.string() +
                  "");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json::Json j = readJson(out / "pipeline_stats.json");
  EXPECT_EQ(j["frames"].get<int>(), 10000);
  EXPECT_EQ(j["camera_errors"].get<int>(), 0);
  EXPECT_LT(j["tracking"]["lost"].get<int>(), 100) << j["tracking"].dump();
  EXPECT_EQ(j["hand_errors"].get<int>(), 0);
  EXPECT_EQ(j["behavior_events_refused"].get<int>(), 0);
  EXPECT_GT(j["behavior_events_sent"].get<int>(), 0);
  EXPECT_TRUE(std::filesystem::exists(out / "pipeline_frame_times.png"));
  std::filesystem::remove_all(out);
}

TEST(LongTier, BenchTrackingFullSpiral) {
  const auto out = std::filesystem::temp_directory_path() / ("imp_long_tracking_" + std::to_string(::getpid()));
  auto r = runImp("bench tracking --json --out " + out.string() + "");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  auto j = json::parseJson(r.output.substr(r.output.find('{')), "bench tracking --json");
  ASSERT_TRUE(j) << r.output;
  EXPECT_EQ((*j)["divergences"].get<int>(), 0) << j->dump();
  std::filesystem::remove_all(out);
}

TEST(LongTier, BenchBehaviorLosesNoEventAcrossADisconnect) {
  auto r = runImp("bench behavior --json");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  auto j = json::parseJson(r.output.substr(r.output.find('{')), "bench behavior --json");
  ASSERT_TRUE(j) << r.output;
  EXPECT_EQ((*j)["events_lost"].get<int>(), 0) << j->dump();
  EXPECT_GT((*j)["fmu_step_ms"]["samples"].get<int>(), 0);
}

// The daemon's configuration for 20k frames (the 100k is `imp bench soak`'s
// default), sampled while the loop runs: nothing grows after the warm-up, and every press
// sent is delivered (none refused, lost or unaccounted).
TEST(LongTier, SoakHoldsMemoryDescriptorsAndThreads) {
  auto r = runImp("bench soak --json --frames 20000");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  auto j = json::parseJson(r.output.substr(r.output.find('{')), "bench soak --json");
  ASSERT_TRUE(j) << r.output;
  EXPECT_EQ((*j)["frames"].get<int>(), 20000);
  EXPECT_LE((*j)["rss_growth_mb"].get<double>(), 1.0) << j->dump();
  EXPECT_EQ((*j)["fd_growth"].get<int>(), 0) << j->dump();
  EXPECT_EQ((*j)["threads_growth"].get<int>(), 0) << j->dump();
  EXPECT_EQ((*j)["events_lost"].get<int>(), 0) << j->dump();
  EXPECT_EQ((*j)["events_unaccounted"].get<int>(), 0) << j->dump();
  EXPECT_EQ((*j)["presses_refused"].get<int>(), 0) << j->dump();
  // The model's events are the soak's presses and the sim rig's own glove events.
  EXPECT_EQ((*j)["events_delivered"].get<int>(), (*j)["events_sent"].get<int>()) << j->dump();
  EXPECT_GE((*j)["events_sent"].get<int>(), (*j)["model_presses"].get<int>()) << j->dump();
  EXPECT_GE((*j)["samples"].get<int>(), 50) << "sampled in the running loop: " << j->dump();
  EXPECT_GT((*j)["model_presses"].get<int>(), 100) << j->dump();
}

// The whole fault matrix (issue 17): every fault injected, every one recovered, no event lost.
TEST(LongTier, EveryFaultOfTheMatrixIsRecovered) {
  auto r = runImp("bench faults --json");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  auto j = json::parseJson(r.output.substr(r.output.find("{\n")), "bench faults --json");
  ASSERT_TRUE(j) << r.output;
  EXPECT_EQ((*j)["faults"].size(), 11u);
  for (const json::Json& f : (*j)["faults"]) {
    if (!f["ran"].get<bool>()) continue;  // a full disk needs a tmpfs mount: it says why in detail
    EXPECT_TRUE(f["recovered"].get<bool>()) << f.dump();
    EXPECT_EQ(f["events_lost"].get<int>(), 0) << f.dump();
  }
}

}  // namespace
}  // namespace imp::test
