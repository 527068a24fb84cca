#pragma once
// `imp bench video [--frames N] [--json]` (issue 27): the session video's codecs on the
// same presented frames of the simulated rig (both eyes, the calibrated 800x600), against
// the Motion-JPEG writer at its default quality, in the same run (video_bench.hpp); then
// the frame loop's CPU time per frame with recording on and off, runs interleaved (off,
// on, off, on: drift on the machine hits both alike), at the camera's own pace.
#include <cstdint>
#include <string>

#include "runtime/bench/composition.hpp"
#include "runtime/core/config_files.hpp"

namespace imp::bench {

struct VideoBenchOptions {
  std::string config = config::kDefaultConfig;
  std::uint64_t frames = 150;      // recorded and encoded by every codec (held in memory: 1.4 MB an eye)
  std::uint64_t loopFrames = 300;  // per loop run; 2 runs with recording, 2 without
  bool json = false;
  std::string out = "out/bench-video";
  int crf = -1;          // vp8/vp9's quality target; -1: the station's default (video.crf)
  int h264Crf = -1;      // h264's; -1: the station's default
  int chroma = 444;      // vp9's and h264's colour planes: 444 (the station's default) or 420
  int bitrateKbps = -1;  // vp8/vp9's ceiling per eye; -1: the station's default (video.bitrate_kbps)
};

// The figures as a table (or JSON) on stdout; the encoded files in `out`.
Status runVideoBench(const VideoBenchOptions& options, const Composition& composition);

}  // namespace imp::bench
