#pragma once
// One video stream into one file with FFmpeg (libavcodec, libavformat, libswscale): VP8 or
// VP9 in WebM, H.264 in fragmented MP4. The only code of the tree that speaks FFmpeg's
// encoding API. The container is written so that a killed process leaves a file that
// plays up to its last cluster/fragment (VideoSettings::clusterS) with no recovery step:
// WebM clusters of at most clusterS, each handed to the disk as it closes; MP4 as
// moof/mdat fragments after an empty moov.
//
// Not thread-safe: one thread (EncoderThread) owns it.
#include <memory>
#include <string>

#include "hal/clock.hpp"
#include "hal/image.hpp"
#include "hal/result.hpp"
#include "runtime/media/video_settings.hpp"

namespace imp::media {

struct EncodedStats {
  std::uint64_t frames = 0;  // encoded and handed to the container
  std::uint64_t bytes = 0;   // of the file, once closed
};

class StreamEncoder {
 public:
  // The file is created here, its header written at the first frame. The output is
  // width x height (even); frames of another size or format are scaled and converted.
  static Result<std::unique_ptr<StreamEncoder>> open(const std::string& path, const VideoSettings& settings,
                                                     int width, int height);
  ~StreamEncoder();
  StreamEncoder(const StreamEncoder&) = delete;
  StreamEncoder& operator=(const StreamEncoder&) = delete;

  // `image`: Rgba8, Rgb8, Bgr8 or Gray8; `timestampNs` on CLOCK_MONOTONIC (its first
  // frame is the stream's time 0; a time not after the last one is moved 1 ms on).
  Status encode(const ImageView& image, TimestampNs timestampNs);
  // Flushes the encoder and writes the trailer (WebM cues, the durations).
  Result<EncodedStats> close();
  const std::string& path() const { return path_; }

 private:
  struct Av;
  StreamEncoder(std::string path, const VideoSettings& settings);
  Status openCodec(int width, int height);
  Status openContainer();
  Status convert(const ImageView& image);
  Status drain();

  std::string path_;
  VideoSettings settings_;
  std::unique_ptr<Av> av_;
  TimestampNs firstNs_ = -1;
  std::int64_t lastPtsMs_ = -1;
  EncodedStats stats_;
  bool closed_ = false;
};

// FFmpeg's words for an error code (av_strerror).
std::string avError(int code);

}  // namespace imp::media
