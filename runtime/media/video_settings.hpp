#pragma once
// The run config's `video:` section: how the session video is encoded (issue 27).
//
//   video:
//     codec: h264       # h264 (fragmented MP4), vp8 | vp9 (WebM), mjpeg (the old AVI writer)
//     scale: 1.0        # of each eye's calibrated size, in (0, 1]
//     chroma: 444       # 444 (vp9 profile 1, h264 High 4:4:4; their default) | 420 (vp8: always)
//     crf: 10           # quality for vp8/vp9 (4..63) and h264 (0..51): lower is better
//     bitrate_kbps: 1500 # vp8/vp9's ceiling per eye (their crf is a constrained quality)
//     cluster_s: 0.5    # the container flushes to disk this often: what a kill can lose
//     queue: 8          # frames waiting per stream before the next one is dropped
//
// H.264 with full-size chroma is the default: on the sim rig's frames it keeps within 1 dB
// of the MJPEG writer at a sixteenth of its bytes and encodes fastest (x264 ultrafast), where
// no 4:2:0 codec comes within 1 dB (4:2:0 itself costs that much); Debian's chromium plays it
// (the console's browser test checks), and fragmented MP4 is readable up to its last fragment
// after a kill. VP8 is the choice for a Chromium without H.264 (docs/video.md).
#include <string>

#include "hal/param_tree.hpp"
#include "hal/result.hpp"

namespace imp::media {

enum class VideoCodec { Vp8, Vp9, H264, Mjpeg };

const char* toString(VideoCodec codec);
// "left.webm" / "left.mp4" / "left.avi" for an eye's stream.
std::string streamFileName(VideoCodec codec, const std::string& stream);

// The ranges `video:` checks, also those of the options that override it (imp bench video).
constexpr int kVpxCrfMin = 4, kVpxCrfMax = 63;
constexpr int kH264CrfMin = 0, kH264CrfMax = 51;
constexpr int kBitrateKbpsMin = 50, kBitrateKbpsMax = 100000;

// vp8/vp9: libvpx's constrained quality under video.bitrate_kbps. h264: x264's crf at
// ultrafast with 4:4:4 and CABAC, chosen with imp bench video (docs/video.md): crf 25 is
// 40.1 dB, 0.83 below MJPEG, at 0.046 of its bytes (crf 23 without CABAC: 40.5 dB at 0.064;
// the simulated oven study wrote 709 MB of video with that, 612 MB with CABAC at crf 23 and
// 446 MB at crf 25, against issue 27's 600); crf 17 buys 0.3 dB for three times the bytes.
inline constexpr int kVpxDefaultCrf = 10;
inline constexpr int kH264DefaultCrf = 25;
// `video.crf` when the config leaves it out, or leaves out `video:` itself: each codec's
// own scale (docs/video.md says how they were chosen against imp bench video).
int defaultCrf(VideoCodec codec);
// Whether the codec has full-size chroma (4:4:4): VP9 (profile 1) and H.264 (High 4:4:4);
// VP8 and the MJPEG writer have 4:2:0 only. Where it has, it is `video.chroma`'s default.
bool hasFullChroma(VideoCodec codec);

struct VideoSettings {
  VideoCodec codec = VideoCodec::H264;
  double scale = 1.0;
  int crf = kH264DefaultCrf;  // defaultCrf(codec): a config without `video:` gets it too
  bool chroma444 = true;   // full-size colour planes (4:4:4) instead of half-size (4:2:0)
  int bitrateKbps = 1500;
  double clusterS = 0.5;
  int queue = 8;
  double fps = 30;  // the camera's rate: a hint for rate control (timestamps are the frames' own)
};

// The config's `video:` (defaults when absent); every error names the file, line and key.
Result<VideoSettings> parseVideoSection(const ParamNode& config);

}  // namespace imp::media
