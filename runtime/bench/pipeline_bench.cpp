#include "runtime/bench/pipeline_bench.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/core/utility.hpp>

#include "runtime/bench/plot.hpp"
#include "runtime/core/run_config.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/run_stats.hpp"

namespace imp::bench {
namespace {

constexpr double kCpuTargetMs = 5.0;

std::string table(const pipeline::RunStats& s) {
  char line[256];
  std::string t;
  auto row = [&](const char* name, const pipeline::Percentiles& p) {
    std::snprintf(line, sizeof line, "  %-14s %9.3f %9.3f %9.3f\n", name, p.p50, p.p99, p.max);
    t += line;
  };
  std::snprintf(line, sizeof line, "imp bench pipeline: %llu stereo frames, budget %.2f ms, renderer %s\n",
                static_cast<unsigned long long>(s.frames), s.budgetMs, s.renderer.c_str());
  t += line;
  t += "  CPU stages: the two eyes' tag detection on two threads, the others on the loop's; OpenCV's own threads off\n";
  t += "  stage [ms]           p50       p99       max\n";
  for (const auto& [name, samples] : s.stageMs) row(name.c_str(), pipeline::percentiles(samples));
  row("cpu_frame", pipeline::percentiles(s.cpuFrameMs));
  row("frame", pipeline::percentiles(s.frameMs));
  const pipeline::Percentiles cpu = pipeline::percentiles(s.cpuFrameMs), lat = pipeline::percentiles(s.latencyMs);
  std::snprintf(line, sizeof line,
                "cpu_frame_ms.p99 %.3f ms (target <= %.1f: %s); deadline misses %llu of %llu (CPU stages), %llu with "
                "rendering\n",
                cpu.p99, kCpuTargetMs, cpu.p99 <= kCpuTargetMs ? "met" : "MISSED",
                static_cast<unsigned long long>(s.deadlineMisses), static_cast<unsigned long long>(s.frames),
                static_cast<unsigned long long>(s.frameDeadlineMisses));
  t += line;
  std::snprintf(line, sizeof line, "degraded: %llu roi-only, %llu pose reused, %llu hand reused; latency p50 %.2f p99 %.2f ms (from %s)\n",
                static_cast<unsigned long long>(s.degraded.roiOnly), static_cast<unsigned long long>(s.degraded.poseReused),
                static_cast<unsigned long long>(s.degraded.handReused), lat.p50, lat.p99,
                s.latencyFromCameraTimestamp ? "camera timestamp" : "acquire: the fast sim's clock is virtual");
  t += line;
  return t;
}

Status writePlot(const pipeline::RunStats& s, const std::string& path) {
  PlotSpec plot;
  plot.title = "Frame times (" + std::to_string(s.frames) + " sim frames)";
  plot.xLabel = "frame";
  plot.yLabel = "ms";
  const auto kept = s.cpuFrameMs.series();  // the first SampleSeries::kKeep frames
  const std::vector<double> cpu(kept.begin(), kept.end());
  for (std::size_t i = 0; i < cpu.size(); ++i) plot.x.push_back(static_cast<double>(i));
  plot.series.push_back({"cpu stages", cpu, 0x2060ff});
  if (s.renderer != "none") {  // --no-render: no render line (it would plot the loop's bookkeeping)
    const auto& render = s.stageMs.at("render");
    const char* label = s.renderer.find("llvmpipe") != std::string::npos ? "render (llvmpipe)" : "render";
    const auto series = render.series();
    plot.series.push_back({label, std::vector<double>(series.begin(), series.end()), 0x20a040});
  }
  plot.series.push_back({"budget", std::vector<double>(cpu.size(), s.budgetMs), 0x303030});
  plot.logY = true;
  return writePlots(path, {plot});
}


// The loop prepared as `imp run` prepares it, with the bench's frames, budget and
// rendering; its stats as a table, JSON, a plot and pipeline_stats.json.
Status runLoop(const PipelineBenchOptions& args, pipeline::Rig& rig, pipeline::LoopOptions& options) {
  options.stages.drawFrames = args.render;
  if (args.budgetHz > 0) options.limits.budgetMs = 1000.0 / args.budgetHz;
  options.limits.frames = args.frames;
  options.hooks.progress = [](std::uint64_t done, std::uint64_t total) {
    if (done % 100 == 0 || done == total)
      std::fprintf(stderr, "\rimp bench pipeline: %llu/%llu frames%s", static_cast<unsigned long long>(done),
                   static_cast<unsigned long long>(total), done == total ? "\n" : "");
  };
  pipeline::FrameLoop loop(rig, options);
  auto stats = loop.run();
  if (options.behavior) options.behavior->stop();
  if (!stats) return std::unexpected(stats.error());
  const std::string png = args.out + "/pipeline_frame_times.png";
  if (auto s = writePlot(*stats, png); !s) return s;
  if (auto s = pipeline::writeTextFile(args.out + "/pipeline_stats.json", stats->toJson()); !s) return s;
  std::cout << (args.json ? stats->toJson() : table(*stats) + "plot: " + png + "\n");
  return {};
}

}  // namespace

Status runPipelineBench(const PipelineBenchOptions& args, const Composition& c) {
  auto config = config::loadRunConfig(args.config);
  if (!config) return std::unexpected(config.error());
  config::setPace(*config, "fast");  // the bench times the loop, not the camera's rate
  if (auto s = config::useNullDisplay(*config); !s) return s;
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) return fail(ErrorCode::Io, args.out + ": cannot create: " + ec.message());
  // OpenCV's own worker threads off: the only parallelism is the loop's, as in a run - the two
  // eyes' tag detection on two threads (EyePair), the other CPU stages on the loop's thread.
  cv::setNumThreads(1);
  return c.withRun(*config, args.out,
                   [&](pipeline::Rig& rig, pipeline::LoopOptions& options) { return runLoop(args, rig, options); });
}

}  // namespace imp::bench
