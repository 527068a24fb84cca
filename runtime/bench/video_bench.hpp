#pragma once
// `imp bench video`'s logic (issue 27): the same recorded stereo frames encoded with each
// codec of the session video and with the Motion-JPEG writer of before (OpenCV's, at
// its default quality) as the baseline, in the same run. Per codec: the encode time per
// eye frame (one stream's call, as each eye has its thread), the bytes a minute of both
// eyes take, and the PSNR of the decoded video (FFmpeg) against the source frames.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "hal/result.hpp"
#include "runtime/core/json.hpp"
#include "runtime/media/video_settings.hpp"

namespace imp::bench {

struct RecordedFrames {
  std::vector<cv::Mat> left, right;  // BGR, one size
  std::vector<TimestampNs> times;    // presentation times, on one clock
  double durationS() const;
};

struct CodecFigures {
  std::string codec;
  double encodeP50Ms = 0, encodeP99Ms = 0;
  double bytesPerMinute = 0;
  double psnrDb = 0;
  std::uint64_t frames = 0, decoded = 0;  // per eye
};

// Encodes `frames` into `dir` (left/right files of the codec). mjpeg: OpenCV's writer.
Result<CodecFigures> benchCodec(const RecordedFrames& frames, const media::VideoSettings& settings, const std::string& dir);

// {"codec", "encode_ms": {"p50", "p99"}, "bytes_per_minute", "psnr_db", "frames", "decoded"}
json::Json toJson(const CodecFigures& f);

}  // namespace imp::bench
