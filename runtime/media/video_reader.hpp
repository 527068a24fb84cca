#pragma once
// Reads a session video back with FFmpeg (libavformat, libavcodec): what the tests and
// `imp bench video` decode to count frames and compare pixels. A file cut short (a
// killed recording) is read up to where it stops, as a player would: no error for that.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::media {

struct DecodedVideo {
  std::string codec;          // FFmpeg's name, e.g. "vp8"
  std::string container;      // e.g. "matroska,webm"
  int width = 0, height = 0;
  std::vector<double> timesS;  // each decoded frame's presentation time
  std::vector<cv::Mat> frames;  // BGR, when asked for
  bool truncated = false;       // the file ended inside a cluster or packet
};

Result<DecodedVideo> decodeVideo(const std::string& path, bool keepFrames);

}  // namespace imp::media
