// `imp bench vhmr --json` as a user runs it with no dataset: it captures the §6.7-sized
// scene first (121 images, a proxy of about 600 vertices), composites a few frames of
// the sim desk (the gloved hand holding the stylus) and prints the figures - as JSON alone on stdout, the capture's
// progress and summary on stderr - and writes its two PNGs.
#include <gtest/gtest.h>

#include <filesystem>

#include "runtime/core/json.hpp"
#include "tests/run_imp.hpp"

namespace imp::test {
namespace {

TEST(VhmrBenchCli, CapturesTheSceneAndPrintsEveryFigureAsJsonAlone) {
  const auto out = std::filesystem::temp_directory_path() / ("imp_bench_vhmr_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const SplitOutcome r = runImpSplit("bench vhmr --json --frames 4 --warmup 1 --out " + out.string());
  ASSERT_EQ(r.exitCode, 0) << r.stderrText;
  auto j = json::parseJson(r.stdoutText, "bench vhmr --json");
  ASSERT_TRUE(j) << j.error().message << "\n" << r.stdoutText;
  EXPECT_NE(r.stderrText.find("121 images kept"), std::string::npos) << r.stderrText;
  EXPECT_EQ((*j)["images"].get<int>(), 121);
  EXPECT_GT((*j)["proxy_vertices"].get<int>(), 500);
  EXPECT_LT((*j)["proxy_vertices"].get<int>(), 700);
  // The first frame comes before the haptic loop's first tick with a tool: plain video.
  const int scored = (*j)["frames_scored"].get<int>();
  EXPECT_GE(scored, 3);
  EXPECT_EQ((*j)["frames_timed"].get<int>(), scored - 1) << "after one warm-up frame";
  EXPECT_NE((*j)["separation"]["source"].get<std::string>().find("haptic loop"), std::string::npos);
  EXPECT_GT((*j)["separation"]["mm_max"].get<double>(), 0) << "the pen rests on the desk: S is not 0";
  // The camouflage beats the plain video by far on the device region, and hides the device.
  EXPECT_GT((*j)["camouflage_psnr_db"].get<double>(), 30);
  EXPECT_LT((*j)["plain_video_psnr_db"].get<double>(), 20);
  EXPECT_LE((*j)["device_pixels_visible_pct"].get<double>(), 0.5);
  // The drawn hand holding the stylus: measured on every eye, moved onto the virtual
  // handle, and where it was seen the IBR shows the room again.
  EXPECT_EQ((*j)["misalignment_eyes_scored"].get<int>(), 2 * scored);
  EXPECT_LT((*j)["misalignment_px_p95"].get<double>(), (*j)["misalignment_uncompensated_px_p95"].get<double>());
  EXPECT_GT((*j)["hand_vacated_pixels"].get<int>(), 1000);
  EXPECT_GT((*j)["hand_vacated_psnr_db"].get<double>(), 25);
  for (const char* q : {"p50", "p99"}) {
    EXPECT_GT((*j)["ibr_ms"][q].get<double>(), 0) << q;
    EXPECT_GT((*j)["cpu_frame_ms"][q].get<double>(), 0) << q;
  }
  // Issue 29: the IBR's own time per frame (with minus without VHMR), a real p99 of it.
  EXPECT_GE((*j)["ibr_ms"]["p99"].get<double>(), (*j)["ibr_ms"]["p50"].get<double>());
  EXPECT_GE((*j)["ibr_ms"]["composite_vhmr_p99"].get<double>(), (*j)["ibr_ms"]["p99"].get<double>());
  for (const char* png : {"difference.png", "contact_sheet.png"}) EXPECT_TRUE(std::filesystem::exists(out / png)) << png;
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace imp::test
