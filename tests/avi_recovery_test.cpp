// A run killed while it writes its Motion-JPEG AVI (SIGKILL: no destructor, no index):
// imp recover-video makes the frames that reached the disk playable again.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "drivers/file/avi_recovery.hpp"
#include "tests/run_imp.hpp"

namespace imp::drivers {
namespace {

namespace fs = std::filesystem;

// Writes `frames` frames in a child that is then killed before it closes the file.
void writeAndGetKilled(const std::string& path, int frames) {
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  if (child == 0) {
    cv::VideoWriter writer(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, cv::Size(160, 120), true);
    cv::Mat frame(120, 160, CV_8UC3);
    for (int i = 0; i < frames; ++i) {
      frame.setTo(cv::Scalar(i * 8 % 256, 100, 200));
      cv::putText(frame, std::to_string(i), {20, 80}, cv::FONT_HERSHEY_SIMPLEX, 2, {255, 255, 255}, 3);
      writer.write(frame);
    }
    (void)!write(ready[1], "x", 1);
    pause();  // killed here, the writer never released
    _exit(0);
  }
  char c;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  close(ready[0]);
  close(ready[1]);
}

int countFrames(const std::string& path) {
  cv::VideoCapture in(path, cv::CAP_OPENCV_MJPEG);
  if (!in.isOpened()) return -1;
  int n = 0;
  for (cv::Mat f; in.read(f) && !f.empty();) ++n;
  return n;
}

TEST(AviRecovery, AKilledRunsVideoIsMadePlayable) {
  const fs::path dir = fs::temp_directory_path() / ("imp_avi_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "frames.avi").string();
  writeAndGetKilled(path, 40);
  ASSERT_GT(fs::file_size(path), 0u);
  const int before = countFrames(path);
  auto r = imp::test::runImp("recover-video " + path);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("frames kept"), std::string::npos) << r.output;
  const int after = countFrames(path);
  EXPECT_GE(after, 30) << "frames before: " << before << "\n" << r.output;  // OpenCV buffers the last few
  EXPECT_GT(after, before);
  auto again = recoverAvi(path);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_TRUE(again->wasFinalized) << "a mended file is left alone";
  fs::remove_all(dir);
}

TEST(AviRecovery, ANonAviIsAClearError) {
  const fs::path file = fs::temp_directory_path() / ("imp_not_avi_" + std::to_string(::getpid()));
  { std::ofstream(file) << "hello"; }
  auto r = recoverAvi(file.string());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not an AVI file"), std::string::npos);
  fs::remove(file);
}

// Issue 30: a folder went into an ifstream and came out as an uncaught ios_failure.
TEST(AviRecovery, AFolderIsAClearErrorAndNoCrash) {
  const fs::path dir = fs::temp_directory_path() / ("imp_avi_dir_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto r = recoverAvi(dir.string());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not a regular file"), std::string::npos) << r.error().message;
  auto cli = imp::test::runImp("recover-video " + dir.string());
  EXPECT_EQ(cli.exitCode, 2) << cli.output;
  EXPECT_NE(cli.output.find(dir.string() + ": not a regular file"), std::string::npos) << cli.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace imp::drivers
