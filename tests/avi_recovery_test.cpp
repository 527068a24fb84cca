// A run killed while it writes its Motion-JPEG AVI (SIGKILL: no destructor, no index):
// imp recover-video makes the frames that reached the disk playable again.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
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

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void writeBytes(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}
std::uint32_t u32(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);  // little-endian, as the machines we run on
  return v;
}

// The offsets of the frame chunks of an intact killed file, in order.
std::vector<std::size_t> chunkOffsets(const std::vector<std::uint8_t>& b) {
  const std::string text(b.begin(), b.end());
  std::vector<std::size_t> out;
  for (std::size_t at = text.find("movi") + 4; at + 8 <= b.size() && text.compare(at, 4, "00dc") == 0;) {
    out.push_back(at);
    at += 8 + u32(b, at + 4) + (u32(b, at + 4) & 1);
  }
  return out;
}

// Issue 30 (D9): a killed AVI whose first chunk's size field was garbage came out as "0
// frames kept", truncated in place from 367 KB to 4 KB. The walk resyncs at the next
// chunk, keeps every complete frame (the one behind the bad header too) in
// NAME.recovered.avi and leaves the original as it was.
TEST(AviRecovery, ADamagedChunkHeaderIsSkippedAndTheOriginalKept) {
  const fs::path dir = fs::temp_directory_path() / ("imp_avi_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string killed = (dir / "killed.avi").string(), bad = (dir / "bad.avi").string();
  writeAndGetKilled(killed, 12);
  std::vector<std::uint8_t> b = readBytes(killed);
  const std::vector<std::size_t> chunks = chunkOffsets(b);
  ASSERT_GE(chunks.size(), 6u);
  const std::size_t cut = chunks[5] + 20;  // killed inside frame 6: frames 1-5 complete
  b.resize(cut);
  const std::uint32_t garbage = 0xfffffff0;
  std::memcpy(b.data() + chunks[0] + 4, &garbage, 4);
  writeBytes(bad, b);
  auto r = imp::test::runImp("recover-video " + bad);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("damaged data skipped at byte " + std::to_string(chunks[0])), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("5 frames kept"), std::string::npos) << r.output;
  EXPECT_EQ(readBytes(bad), b) << "the original is left as it was";
  EXPECT_EQ(countFrames((dir / "bad.recovered.avi").string()), 5);
  // Damage nothing follows: the frames before it are kept beside, exit 2 naming the byte.
  std::vector<std::uint8_t> worse = b;
  std::memcpy(worse.data() + chunks[3] + 4, &garbage, 4);
  for (std::size_t k = 4; k < 6; ++k) std::memcpy(worse.data() + chunks[k], "XXXX", 4);
  writeBytes(bad, worse);
  auto d = imp::test::runImp("recover-video " + bad);
  EXPECT_EQ(d.exitCode, 2) << d.output;
  EXPECT_NE(d.output.find("damaged from byte " + std::to_string(chunks[3]) + " to the end"), std::string::npos)
      << d.output;
  EXPECT_EQ(readBytes(bad), worse);
  EXPECT_EQ(countFrames((dir / "bad.recovered.avi").string()), 3) << "frame 1 behind its bad header, 2 and 3";
  fs::remove_all(dir);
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
