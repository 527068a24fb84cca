#include "runtime/app/bench_video.hpp"

#include "runtime/app/command.hpp"
#include "runtime/media/video_settings.hpp"

namespace imp::app {
namespace {

constexpr std::uint64_t kMaxBenchFrames = 100'000;

}  // namespace

CLI::App* addBenchVideo(CLI::App& bench, bench::VideoBenchOptions& args) {
  CLI::App* v = bench.add_subcommand("video", "Session video codecs vs Motion-JPEG on the sim rig's frames; recording's cost to the loop");
  v->add_option("--config", args.config, "Run config (its display is replaced by the null one)")->capture_default_str();
  v->add_option("--frames", args.frames, "Stereo frames to encode")->capture_default_str()->check(CLI::Range(std::uint64_t{2}, kMaxBenchFrames));
  v->add_option("--loop-frames", args.loopFrames, "Frames per loop run (4 runs)")->capture_default_str()->check(CLI::Range(std::uint64_t{2}, kMaxBenchFrames));
  v->add_flag("--json", args.json, "Print the figures as JSON");
  v->add_option("--crf", args.crf, "vp8/vp9 quality target (default: the station's video.crf)")->check(CLI::Range(media::kVpxCrfMin, media::kVpxCrfMax));
  v->add_option("--chroma", args.chroma, "vp9 and h264 colour planes: 420 (half size) or 444 (full size)")
      ->check(CLI::IsMember({420, 444}))->capture_default_str();
  v->add_option("--h264-crf", args.h264Crf, "h264 quality target (default: the station's video.crf for h264)")
      ->check(CLI::Range(media::kH264CrfMin, media::kH264CrfMax));
  v->add_option("--bitrate-kbps", args.bitrateKbps, "vp8/vp9 bit-rate ceiling per eye (default: the station's video.bitrate_kbps)")
      ->check(CLI::Range(media::kBitrateKbpsMin, media::kBitrateKbpsMax));
  v->add_option("--out", args.out, "Directory for the encoded files")->capture_default_str();
  return v;
}

}  // namespace imp::app
