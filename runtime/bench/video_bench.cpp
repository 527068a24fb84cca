#include "runtime/bench/video_bench.hpp"

#include <filesystem>
#include <opencv2/videoio.hpp>

#include "runtime/core/sample_series.hpp"
#include "runtime/media/stream_encoder.hpp"
#include "runtime/media/video_reader.hpp"

namespace imp::bench {
namespace {

ImageView viewOf(const cv::Mat& m) {
  return ImageView{m.cols, m.rows, m.step, PixelFormat::Bgr8, const_cast<std::uint8_t*>(m.data)};
}

// The old session video: OpenCV's own Motion-JPEG writer at its default quality.
Status encodeMjpeg(const std::vector<cv::Mat>& eye, double fps, const std::string& path, std::vector<double>& ms) {
  cv::VideoWriter w(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, eye.front().size(), true);
  if (!w.isOpened()) return fail(ErrorCode::Io, path + ": cannot open for writing (Motion-JPEG AVI)");
  for (const cv::Mat& f : eye) {
    const TimestampNs t0 = monotonicNowNs();
    w.write(f);
    ms.push_back(static_cast<double>(monotonicNowNs() - t0) * 1e-6);
  }
  w.release();
  return {};
}

Status encodeFfmpeg(const std::vector<cv::Mat>& eye, const std::vector<TimestampNs>& times,
                    const media::VideoSettings& s, const std::string& path, std::vector<double>& ms) {
  const cv::Size size = eye.front().size();
  auto enc = media::StreamEncoder::open(path, s, size.width & ~1, size.height & ~1);
  if (!enc) return std::unexpected(enc.error());
  for (std::size_t i = 0; i < eye.size(); ++i) {
    const TimestampNs t0 = monotonicNowNs();
    if (auto r = (*enc)->encode(viewOf(eye[i]), times[i]); !r) return r;
    ms.push_back(static_cast<double>(monotonicNowNs() - t0) * 1e-6);
  }
  auto done = (*enc)->close();
  if (!done) return std::unexpected(done.error());
  return {};
}

// The mean PSNR of the decoded frames against the sources, frame by frame.
Result<double> decodedPsnr(const std::string& path, const std::vector<cv::Mat>& eye, std::uint64_t& decoded) {
  auto video = media::decodeVideo(path, true);
  if (!video) return std::unexpected(video.error());
  decoded = video->frames.size();
  if (video->frames.size() != eye.size())
    return fail(ErrorCode::InvalidArgument, path + ": decoded " + std::to_string(video->frames.size()) + " frames of " +
                                                std::to_string(eye.size()));
  double sum = 0;
  for (std::size_t i = 0; i < eye.size(); ++i) sum += std::min(99.0, cv::PSNR(video->frames[i], eye[i]));
  return sum / static_cast<double>(eye.size());
}

}  // namespace

double RecordedFrames::durationS() const {
  if (times.size() < 2) return 0;
  // n frames cover n intervals: the last one is as long as the mean of the others.
  const double span = nsToSeconds(times.back() - times.front());
  return span * static_cast<double>(times.size()) / static_cast<double>(times.size() - 1);
}

Result<CodecFigures> benchCodec(const RecordedFrames& frames, const media::VideoSettings& settings, const std::string& dir) {
  if (frames.left.empty() || frames.left.size() != frames.right.size() || frames.times.size() != frames.left.size())
    return fail(ErrorCode::InvalidArgument, "bench video: no frames, or the eyes differ in count");
  CodecFigures f;
  f.codec = media::toString(settings.codec);
  f.frames = frames.left.size();
  std::vector<double> ms;
  ms.reserve(2 * frames.left.size());
  std::uint64_t bytes = 0;
  double psnr = 0;
  for (int e = 0; e < 2; ++e) {
    const std::vector<cv::Mat>& eye = e == 0 ? frames.left : frames.right;
    const std::string path = dir + "/" + media::streamFileName(settings.codec, e == 0 ? "left" : "right");
    const Status s = settings.codec == media::VideoCodec::Mjpeg ? encodeMjpeg(eye, settings.fps, path, ms)
                                                                 : encodeFfmpeg(eye, frames.times, settings, path, ms);
    if (!s) return std::unexpected(s.error());
    std::error_code ec;
    bytes += std::filesystem::file_size(path, ec);
    auto p = decodedPsnr(path, eye, f.decoded);
    if (!p) return std::unexpected(p.error());
    psnr += *p / 2;
  }
  f.encodeP50Ms = quantile(ms, 0.5);
  f.encodeP99Ms = quantile(ms, 0.99);
  f.psnrDb = psnr;
  const double minutes = frames.durationS() / 60.0;
  f.bytesPerMinute = minutes > 0 ? static_cast<double>(bytes) / minutes : 0;
  return f;
}

json::Json toJson(const CodecFigures& f) {
  return {{"codec", f.codec},
          {"encode_ms", {{"p50", json::fixed(f.encodeP50Ms, 3)}, {"p99", json::fixed(f.encodeP99Ms, 3)}}},
          {"bytes_per_minute", static_cast<std::uint64_t>(f.bytesPerMinute)},
          {"psnr_db", json::fixed(f.psnrDb, 2)},
          {"frames", f.frames},
          {"decoded", f.decoded}};
}

}  // namespace imp::bench
