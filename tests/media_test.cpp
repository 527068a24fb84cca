// Session video with FFmpeg (issue 27): what the encoder writes decodes to the same
// number of frames and to pixels close to the source; a recording killed with SIGKILL
// is readable, with no recovery step, to within a second of the kill; a full queue drops
// and counts; the presented-frame slot hands readers whole frames only; `video:` errors
// name the key.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "runtime/core/presented_frame.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "runtime/media/encoder_thread.hpp"
#include "runtime/media/stream_encoder.hpp"
#include "runtime/media/video_reader.hpp"
#include "tests/scratch_dir.hpp"

namespace fs = std::filesystem;
using namespace imp;
using namespace imp::media;

namespace {

fs::path freshDir(const std::string& name) { return test::scratchDir("video_media_" + name); }

// A desk-like picture that moves: a gradient, a few boxes, a circle sliding across, and
// the frame's number as text - enough texture that a wrong frame shows in the PSNR.
cv::Mat sceneFrame(int i, int w, int h) {
  cv::Mat img(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at<cv::Vec3b>(y, x) = cv::Vec3b(uchar(x * 255 / w), uchar(y * 255 / h), 90);
  cv::rectangle(img, {w / 5, h / 3, w / 4, h / 3}, {30, 160, 220}, cv::FILLED);
  cv::circle(img, {(i * 4) % w, h / 2}, h / 8, {240, 240, 240}, cv::FILLED);
  cv::putText(img, std::to_string(i), {10, h - 10}, cv::FONT_HERSHEY_SIMPLEX, 1.0, {0, 0, 0}, 2);
  return img;
}

ImageView viewOf(cv::Mat& m) { return ImageView{m.cols, m.rows, m.step, PixelFormat::Bgr8, m.data}; }

constexpr TimestampNs kFrameNs = 33'333'333;

}  // namespace

class EveryCodec : public ::testing::TestWithParam<VideoCodec> {};

TEST_P(EveryCodec, DecodesToTheFramesEncoded) {
  const fs::path dir = freshDir(toString(GetParam()));
  VideoSettings s;
  s.codec = GetParam();
  const std::string path = (dir / streamFileName(s.codec, "left")).string();
  auto enc = StreamEncoder::open(path, s, 320, 240);
  ASSERT_TRUE(enc) << enc.error().message;
  std::vector<cv::Mat> source;
  constexpr int kFrames = 45;
  for (int i = 0; i < kFrames; ++i) {
    source.push_back(sceneFrame(i, 320, 240));
    ASSERT_TRUE((*enc)->encode(viewOf(source.back()), 1'000'000'000 + i * kFrameNs));
  }
  auto done = (*enc)->close();
  ASSERT_TRUE(done) << done.error().message;
  EXPECT_EQ(done->frames, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(done->bytes, fs::file_size(path));
  auto video = decodeVideo(path, true);
  ASSERT_TRUE(video) << video.error().message;
  EXPECT_FALSE(video->truncated);
  ASSERT_EQ(video->frames.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(video->width, 320);
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_NEAR(video->timesS[static_cast<std::size_t>(i)], i / 30.0, 0.002) << "frame " << i << "'s own time";
    // 4:2:0 and a realtime encoder: close, and far closer than the neighbouring frame.
    const double psnr = cv::PSNR(video->frames[static_cast<std::size_t>(i)], source[static_cast<std::size_t>(i)]);
    EXPECT_GT(psnr, 30.0) << "frame " << i;
    if (i > 0) EXPECT_GT(psnr, cv::PSNR(video->frames[static_cast<std::size_t>(i)], source[static_cast<std::size_t>(i - 1)]) + 3);
  }
}

INSTANTIATE_TEST_SUITE_P(Video, EveryCodec, ::testing::Values(VideoCodec::Vp8, VideoCodec::Vp9, VideoCodec::H264),
                         [](const auto& info) { return std::string(toString(info.param)); });

// video.chroma 444 (issue 27's PSNR target): colour planes at full size, so the sharp colour
// edges of a rendered product survive where 4:2:0 halves them - at the same quality target
// the decoded frames are measurably closer to the source. MJPEG and 4:2:0 codecs stop near
// 41 dB on the sim rig's frames however many bytes they spend (docs/video.md).
class FullChroma : public ::testing::TestWithParam<VideoCodec> {};

double meanPsnr(VideoCodec codec, bool full, const fs::path& dir) {
  VideoSettings s;
  s.codec = codec;
  s.chroma444 = full;
  s.crf = codec == VideoCodec::H264 ? 12 : 4;
  s.bitrateKbps = 20000;
  const std::string path = (dir / streamFileName(codec, full ? "full" : "half")).string();
  auto enc = StreamEncoder::open(path, s, 320, 240);
  EXPECT_TRUE(enc) << enc.error().message;
  if (!enc) return 0;
  std::vector<cv::Mat> source;
  for (int i = 0; i < 10; ++i) {
    source.push_back(sceneFrame(i, 320, 240));
    EXPECT_TRUE((*enc)->encode(viewOf(source.back()), 1'000'000'000 + i * kFrameNs));
  }
  EXPECT_TRUE((*enc)->close());
  auto video = decodeVideo(path, true);
  EXPECT_TRUE(video && video->frames.size() == source.size());
  if (!video || video->frames.size() != source.size()) return 0;
  double sum = 0;
  for (std::size_t i = 0; i < source.size(); ++i) sum += cv::PSNR(video->frames[i], source[i]);
  return sum / static_cast<double>(source.size());
}

TEST_P(FullChroma, KeepsColourEdgesThatHalfSizeChromaBlurs) {
  const fs::path dir = freshDir(std::string("chroma_") + toString(GetParam()));
  const double half = meanPsnr(GetParam(), false, dir), full = meanPsnr(GetParam(), true, dir);
  EXPECT_GT(full, half + 1.0) << "4:4:4 " << full << " dB against 4:2:0 " << half << " dB";
}

INSTANTIATE_TEST_SUITE_P(Video, FullChroma, ::testing::Values(VideoCodec::Vp9, VideoCodec::H264),
                         [](const auto& info) { return std::string(toString(info.param)); });

// Issue 30's rule for every file the station writes: a link planted at the video's name is
// replaced by the new file, and what it pointed at is left as it was.
TEST(StreamEncoder, ALinkAtTheNameIsReplacedNotWrittenThrough) {
  const fs::path dir = freshDir("link");
  const fs::path target = dir / "precious.txt", path = dir / "left.webm";
  std::ofstream(target) << "keep";
  fs::create_symlink(target, path);
  auto enc = StreamEncoder::open(path.string(), VideoSettings{}, 320, 240);
  ASSERT_TRUE(enc) << enc.error().message;
  cv::Mat frame = sceneFrame(0, 320, 240);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE((*enc)->encode(viewOf(frame), 1'000'000'000 + i * kFrameNs));
  ASSERT_TRUE((*enc)->close());
  EXPECT_FALSE(fs::is_symlink(path));
  EXPECT_GT(fs::file_size(path), 0u);
  std::ifstream in(target);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "keep");
}

// A child records in real time and is killed 2 s in; the file, as it is on disk, decodes
// to within a second of the kill (clusters of 0.5 s), with no recovery step.
TEST(KilledRecording, PlaysToWithinASecondOfTheKill) {
  const fs::path dir = freshDir("kill");
  const std::string path = (dir / "left.webm").string();
  int started[2];
  ASSERT_EQ(::pipe(started), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    VideoSettings s;
    auto t = EncoderThread::start(path, s, 320, 240);
    if (!t) ::_exit(3);
    for (int i = 0;; ++i) {
      cv::Mat f = sceneFrame(i, 320, 240);
      (*t)->offer(viewOf(f), monotonicNowNs());
      if (i == 0 && ::write(started[1], "x", 1) != 1) ::_exit(4);
      std::this_thread::sleep_for(std::chrono::nanoseconds(kFrameNs));
    }
  }
  char c = 0;
  ASSERT_EQ(::read(started[0], &c, 1), 1) << "the child did not start recording";
  std::this_thread::sleep_for(std::chrono::seconds(2));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  auto video = decodeVideo(path, false);
  ASSERT_TRUE(video) << video.error().message;
  ASSERT_FALSE(video->timesS.empty());
  EXPECT_GE(video->timesS.back(), 2.0 - 1.0) << video->timesS.size() << " frames decoded";
  EXPECT_GE(video->timesS.size(), 30u);
}

TEST(EncoderThread, AFullQueueDropsAndCounts) {
  const fs::path dir = freshDir("drops");
  VideoSettings s;
  s.queue = 1;
  auto t = EncoderThread::start((dir / "left.webm").string(), s, 320, 240);
  ASSERT_TRUE(t) << t.error().message;
  cv::Mat f = sceneFrame(0, 320, 240);
  std::uint64_t refused = 0;
  for (int i = 0; i < 60; ++i)
    if (!(*t)->offer(viewOf(f), i * kFrameNs)) ++refused;  // no pause: the encoder cannot keep up
  const StreamStats st = (*t)->close();
  EXPECT_TRUE(st.error.empty()) << st.error;
  EXPECT_GT(st.dropped, 0u);
  EXPECT_EQ(st.dropped, refused);
  EXPECT_EQ(st.written + st.dropped, 60u);
  auto video = decodeVideo((dir / "left.webm").string(), false);
  ASSERT_TRUE(video);
  EXPECT_EQ(video->timesS.size(), st.written);
}

TEST(EncoderThread, NamesAFileItCannotWrite) {
  auto t = EncoderThread::start("/proc/no/such/left.webm", VideoSettings{}, 320, 240);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("/proc/no/such/left.webm"), std::string::npos) << t.error().message;
}

TEST(VideoSection, ErrorsNameTheKey) {
  auto parse = [](const std::string& text) {
    auto node = config::parseYaml(text, "run.yaml");
    EXPECT_TRUE(node);
    return parseVideoSection(*node);
  };
  auto d = parse("rig: {}\n");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->codec, VideoCodec::H264) << "the default";
  EXPECT_TRUE(d->chroma444) << "full chroma by default";
  EXPECT_EQ(d->crf, defaultCrf(VideoCodec::H264));
  auto h = parse("video: {codec: h264, crf: 23}\n");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->codec, VideoCodec::H264);
  EXPECT_EQ(h->crf, 23);  // as written, not the default (25)
  EXPECT_EQ(parse("video: {codec: vp9}\n")->crf, defaultCrf(VideoCodec::Vp9)) << "each codec's own default crf";
  EXPECT_EQ(parse("video: {codec: h264}\n")->crf, defaultCrf(VideoCodec::H264));
  EXPECT_TRUE(parse("video: {codec: vp9}\n")->chroma444) << "4:4:4 where the codec has it";
  EXPECT_FALSE(parse("video: {codec: vp9, chroma: 420}\n")->chroma444);
  EXPECT_FALSE(parse("video: {codec: vp8}\n")->chroma444);
  auto vp8full = parse("video: {codec: vp8, chroma: 444}\n");
  ASSERT_FALSE(vp8full) << "VP8 has no 4:4:4";
  EXPECT_NE(vp8full.error().message.find("video.chroma"), std::string::npos) << vp8full.error().message;
  for (const char* bad : {"video: {codec: theora}\n", "video: {scale: 0}\n", "video: {cluster_s: 60}\n",
                          "video: {queue: 0}\n", "video: {codecs: vp8}\n", "video: vp8\n",
                          "video: {codec: vp9, chroma: 422}\n", "video: {codec: h264, crf: 52}\n"}) {
    auto r = parse(bad);
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error().message.find("run.yaml:1"), std::string::npos) << r.error().message;
  }
  auto r = parse("video: {codec: theora}\n");
  EXPECT_NE(r.error().message.find("video.codec"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("theora"), std::string::npos);
}
