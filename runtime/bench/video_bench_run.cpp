#include "runtime/bench/video_bench_run.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <opencv2/imgproc.hpp>

#include "runtime/bench/video_bench.hpp"
#include "runtime/core/run_config.hpp"
#include "runtime/core/sample_series.hpp"
#include "runtime/study/session_video.hpp"

namespace imp::bench {
namespace {

struct LoopCost {
  std::vector<double> cpuMs[2], frameMs[2];  // [0] recording off, [1] on
  std::uint64_t written = 0, dropped = 0;
};

// The run config at `pace` with the null display, prepared as `imp run` prepares it; `body`
// gets the config too.
using ConfigRunBody = std::function<Status(const ParamNode& config, pipeline::Rig& rig, pipeline::LoopOptions& options)>;
Status withRunAt(const VideoBenchOptions& args, const Composition& c, const std::string& pace, const ConfigRunBody& body) {
  auto config = config::loadRunConfig(args.config);
  if (!config) return std::unexpected(config.error());
  config::setPace(*config, pace);
  if (auto s = config::useNullDisplay(*config); !s) return s;
  return c.withRun(*config, args.out,
                   [&](pipeline::Rig& rig, pipeline::LoopOptions& options) { return body(*config, rig, options); });
}

cv::Mat toBgr(const ImageView& v) {
  cv::Mat src(v.height, v.width, v.format == PixelFormat::Rgba8 ? CV_8UC4 : CV_8UC3, v.data, v.stride), bgr;
  if (v.format == PixelFormat::Rgba8) cv::cvtColor(src, bgr, cv::COLOR_RGBA2BGR);
  else bgr = src.clone();
  return bgr;
}

// The presented frames of one fast run, kept in memory (BGR), with their camera times.
Result<RecordedFrames> recordFrames(const VideoBenchOptions& args, const Composition& c) {
  RecordedFrames frames;
  auto run = withRunAt(args, c, "fast", [&](const ParamNode&, pipeline::Rig& rig, pipeline::LoopOptions& o) -> Status {
    o.limits.frames = args.frames;
    o.hooks.onPresentedFrame = [&frames](const PresentedFrame& f) {
      frames.left.push_back(toBgr(f.left));
      frames.right.push_back(toBgr(f.right));
      frames.times.push_back(f.captureNs);
    };
    pipeline::FrameLoop loop(rig, o);
    auto stats = loop.run();
    if (!stats) return std::unexpected(stats.error());
    return {};
  });
  if (!run) return std::unexpected(run.error());
  return frames;
}

// A run's frames' CPU and wall times, into the recording or the non-recording side.
void addCost(const pipeline::RunStats& stats, bool recording, LoopCost& cost) {
  const auto cpu = stats.cpuFrameMs.series(), frame = stats.frameMs.series();
  cost.cpuMs[recording].insert(cost.cpuMs[recording].end(), cpu.begin(), cpu.end());
  cost.frameMs[recording].insert(cost.frameMs[recording].end(), frame.begin(), frame.end());
}

// One run at the camera's pace, recording (the station's codec) or not.
Status loopRun(const VideoBenchOptions& args, const Composition& c, bool recording, int block, LoopCost& cost) {
  return withRunAt(args, c, "realtime", [&](const ParamNode& config, pipeline::Rig& rig, pipeline::LoopOptions& o) -> Status {
    o.limits.frames = args.loopFrames;
    std::unique_ptr<study::SessionVideo> video;
    if (recording) {
      auto setup = study::sessionVideoSetup(config, rig.camera.get());
      if (!setup) return std::unexpected(setup.error());
      const std::string dir = args.out + "/loop-" + std::to_string(block);
      std::filesystem::create_directories(dir);
      video = std::make_unique<study::SessionVideo>(dir, setup->settings, setup->eyeWidth, setup->eyeHeight);
      o.hooks.onPresentedFrame = [&video](const PresentedFrame& f) { video->offer(f); };
    }
    pipeline::FrameLoop loop(rig, o);
    auto stats = loop.run();
    if (!stats) return std::unexpected(stats.error());
    addCost(*stats, recording, cost);
    if (video) {
      const study::VideoStats v = video->close();
      cost.written += v.written, cost.dropped += v.dropped;
    }
    return {};
  });
}

json::Json loopJson(const LoopCost& c) {
  auto p99 = [](const std::vector<double>& v) { return json::fixed(quantile(v, 0.99), 3); };
  const double delta = quantile(c.cpuMs[1], 0.99) - quantile(c.cpuMs[0], 0.99);
  return {{"cpu_frame_ms", {{"off", {{"p99", p99(c.cpuMs[0])}}}, {"on", {{"p99", p99(c.cpuMs[1])}}}}},
          {"frame_ms", {{"off", {{"p99", p99(c.frameMs[0])}}}, {"on", {{"p99", p99(c.frameMs[1])}}}}},
          {"recording_cost_cpu_p99_ms", json::fixed(delta, 3)},
          {"recording_cost_target_ms", 0.5},
          {"video_frames", c.written},
          {"video_dropped", c.dropped}};
}

Result<json::Json> codecsJson(const RecordedFrames& frames, const media::VideoSettings& base,
                              const VideoBenchOptions& args) {
  const std::string& out = args.out;
  json::Json codecs = json::Json::array();
  std::optional<CodecFigures> mjpeg;
  for (media::VideoCodec c : {media::VideoCodec::Mjpeg, media::VideoCodec::Vp8, media::VideoCodec::Vp9, media::VideoCodec::H264}) {
    media::VideoSettings s = base;
    s.codec = c;
    // Each codec at the quality the station would record with (its default crf), unless told.
    s.chroma444 = args.chroma == 444 && media::hasFullChroma(c);
    s.crf = c == media::VideoCodec::H264 ? (args.h264Crf >= 0 ? args.h264Crf : media::defaultCrf(c))
                                         : (args.crf >= 0 ? args.crf : media::defaultCrf(c));
    const std::string dir = out + "/" + media::toString(c);
    std::filesystem::create_directories(dir);
    std::fprintf(stderr, "imp bench video: encoding %zu frames with %s\n", frames.left.size(), media::toString(c));
    auto f = benchCodec(frames, s, dir);
    if (!f) return std::unexpected(f.error());
    json::Json j = toJson(*f);
    if (!mjpeg) mjpeg = *f;
    j["bytes_vs_mjpeg"] = json::fixed(f->bytesPerMinute / std::max(1.0, mjpeg->bytesPerMinute), 4);
    j["psnr_vs_mjpeg_db"] = json::fixed(f->psnrDb - mjpeg->psnrDb, 2);
    codecs.push_back(j);
  }
  return codecs;
}

std::string videoBenchTable(const json::Json& r) {
  std::string t = "imp bench video: " + std::to_string(r["frames"].get<std::uint64_t>()) + " stereo frames " +
                  r["size"].get<std::string>() + "\n  codec   encode p50 / p99 [ms]  MB/min   vs mjpeg   PSNR dB (vs mjpeg)\n";
  char line[200];
  for (const json::Json& c : r["codecs"]) {
    std::snprintf(line, sizeof line, "  %-6s %8.2f / %6.2f       %7.1f   %6.3f    %6.2f (%+.2f)\n",
                  c["codec"].get<std::string>().c_str(), c["encode_ms"]["p50"].get<double>(),
                  c["encode_ms"]["p99"].get<double>(), c["bytes_per_minute"].get<double>() / 1e6,
                  c["bytes_vs_mjpeg"].get<double>(), c["psnr_db"].get<double>(), c["psnr_vs_mjpeg_db"].get<double>());
    t += line;
  }
  const json::Json& l = r["loop"];
  std::snprintf(line, sizeof line, "loop cpu_frame_ms.p99: off %.3f, on %.3f (cost %.3f ms, target <= 0.5); frame_ms.p99 off %.3f, on %.3f\n",
                l["cpu_frame_ms"]["off"]["p99"].get<double>(), l["cpu_frame_ms"]["on"]["p99"].get<double>(),
                l["recording_cost_cpu_p99_ms"].get<double>(), l["frame_ms"]["off"]["p99"].get<double>(),
                l["frame_ms"]["on"]["p99"].get<double>());
  return t + line;
}

}  // namespace

Status runVideoBench(const VideoBenchOptions& args, const Composition& c) {
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) return fail(ErrorCode::Io, args.out + ": cannot create: " + ec.message());
  auto frames = recordFrames(args, c);
  if (!frames) return std::unexpected(frames.error());
  if (frames->left.empty()) return fail(ErrorCode::Internal, "bench video: the run presented no frames");
  media::VideoSettings base;
  base.fps = frames->times.size() / std::max(1e-9, frames->durationS());
  if (args.bitrateKbps >= 0) base.bitrateKbps = args.bitrateKbps;
  auto codecs = codecsJson(*frames, base, args);
  if (!codecs) return std::unexpected(codecs.error());
  LoopCost cost;
  for (int block = 0; block < 4; ++block)  // off, on, off, on: drift on the machine hits both alike
    if (auto s = loopRun(args, c, block % 2 == 1, block, cost); !s) return s;
  const cv::Size size = frames->left.front().size();
  json::Json result = {{"frames", frames->left.size()},
                       {"size", std::to_string(size.width) + "x" + std::to_string(size.height)},
                       {"codecs", *codecs},
                       {"loop", loopJson(cost)}};
  std::cout << (args.json ? json::formatJson(result, json::Layout::Block) + "\n" : videoBenchTable(result));
  return {};
}

}  // namespace imp::bench
