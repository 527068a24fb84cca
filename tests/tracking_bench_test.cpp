#include <gtest/gtest.h>

#include <filesystem>

#include "runtime/bench/tracking_bench.hpp"

namespace imp {
namespace {

// Without corner noise every method recovers the spiral's poses exactly: the
// harness (rig, spiral, corner order for OpenCV, error measures) is right.
TEST(TrackingBench, NoiseFreeRunsAreExactForEveryMethod) {
  bench::TrackingBenchOptions o;
  o.positions = 40;
  o.runs = 1;
  o.noisePx = 0;
  auto r = bench::runTrackingBench(o);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->poses, 40);
  EXPECT_EQ(r->divergences, 0);
  for (int m = 0; m < bench::kMethods; ++m) {
    EXPECT_LT(r->transErrMmAt2m[m], 1e-3) << bench::kMethodNames[m];
    EXPECT_LT(r->rotErrDegAt2m[m], 1e-4) << bench::kMethodNames[m];
  }
}

TEST(TrackingBench, NoiseGrowsWithDistanceAndStereoLmBeatsMonoLm) {
  bench::TrackingBenchOptions o;
  o.positions = 60;
  o.runs = 10;
  auto r = bench::runTrackingBench(o);
  ASSERT_TRUE(r);
  ASSERT_GE(r->bins.size(), 10u);
  const auto& nearBin = r->bins.front();
  const auto& farBin = r->bins.back();
  EXPECT_LT(nearBin.transErrMm[1], farBin.transErrMm[1]);  // mono LM
  EXPECT_LT(r->transErrMmAt2m[3], r->transErrMmAt2m[1]);    // stereo LM < mono LM
  EXPECT_LT(r->transErrMmAt2m[1], r->transErrMmAt2m[0]);    // LM < linear
  const auto dir = std::filesystem::temp_directory_path() / ("imp_tb_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(bench::writeTrackingBenchFiles(*r, dir.string()));
  EXPECT_GT(std::filesystem::file_size(dir / "tracking_translation.png"), 1000u);
  EXPECT_TRUE(std::filesystem::exists(dir / "tracking_bench.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace imp
