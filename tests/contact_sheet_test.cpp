// The run's contact sheet: spread over the frames really presented, and written without
// following a link planted at its name.
#include "runtime/pipeline/contact_sheet.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace imp::pipeline {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint64_t> offered(std::uint64_t frames) {
  std::vector<std::uint8_t> pixels(64 * 48 * 3, 90);
  CompositedFrame f;
  f.left = {64, 48, 64 * 3, PixelFormat::Bgr8, pixels.data()};
  ContactSheet sheet;
  for (std::uint64_t i = 0; i < frames; ++i) sheet.offer(f, i, static_cast<double>(i) / 30);
  return sheet.shownFrames();
}

// Issue 30: a run stopped by SIGINT at frame 27 of 300 made a sheet of 1 frame, spread over
// the 300 planned. It is spread over what was presented, however many frames that was.
TEST(ContactSheet, SpreadsOverTheFramesPresented) {
  for (std::uint64_t frames : {27u, 300u, 5000u}) {
    const std::vector<std::uint64_t> shown = offered(frames);
    ASSERT_EQ(shown.size(), 6u) << frames;
    EXPECT_EQ(shown.front(), 0u);
    EXPECT_GE(shown.back(), frames * 3 / 4) << frames << " frames: the last tile is from the end of the run";
    for (std::size_t i = 1; i < shown.size(); ++i) {
      const double gap = static_cast<double>(shown[i] - shown[i - 1]);
      EXPECT_GT(gap, 0.5 * static_cast<double>(shown.back()) / 5) << frames << " frames: evenly spread";
    }
  }
  EXPECT_EQ(offered(4), (std::vector<std::uint64_t>{0, 1, 2, 3}));
}

// Issue 30: a link planted at contact_sheet.png had its target overwritten.
TEST(ContactSheet, ALinkAtItsNameIsReplacedNotFollowed) {
  const fs::path dir = fs::temp_directory_path() / ("imp_contact_sheet_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "victim.txt") << "keep me";
  fs::create_symlink(dir / "victim.txt", dir / "contact_sheet.png");
  std::vector<std::uint8_t> pixels(64 * 48 * 3, 90);
  CompositedFrame f;
  f.left = {64, 48, 64 * 3, PixelFormat::Bgr8, pixels.data()};
  ContactSheet sheet;
  for (std::uint64_t i = 0; i < 10; ++i) sheet.offer(f, i, 0);
  ASSERT_TRUE(sheet.write((dir / "contact_sheet.png").string()));
  std::ifstream victim(dir / "victim.txt");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(victim), {}), "keep me");
  EXPECT_FALSE(fs::is_symlink(dir / "contact_sheet.png"));
  EXPECT_FALSE(cv::imread((dir / "contact_sheet.png").string()).empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace imp::pipeline
