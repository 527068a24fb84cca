#include "runtime/bench/soak_bench.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "runtime/core/json.hpp"
#include "runtime/core/run_config.hpp"
#include "runtime/pipeline/frame_loop.hpp"

namespace imp::bench {
namespace {

// What the process holds now, from /proc/self.
struct Footprint {
  double rssMb = 0;
  long fds = 0, threads = 0;
};

Footprint footprint() {
  Footprint f;
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  if (statm >> pages >> resident) f.rssMb = static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1 << 20);
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator("/proc/self/fd", ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec))
    ++f.fds;
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Threads:", 0) == 0) f.threads = std::stol(line.substr(8));
  return f;
}

struct SoakResult {
  std::uint64_t frames = 0, presses = 0, deadlineMisses = 0, eventsLost = 0, eventsSent = 0;
  Footprint warm, end;
};

std::string soakJson(const SoakResult& r) {
  const json::Json j = {{"frames", r.frames},
                        {"rss_mb", {{"after_warmup", json::fixed(r.warm.rssMb, 2)}, {"end", json::fixed(r.end.rssMb, 2)}}},
                        {"rss_growth_mb", json::fixed(r.end.rssMb - r.warm.rssMb, 2)},
                        {"fd_growth", r.end.fds - r.warm.fds},
                        {"threads_growth", r.end.threads - r.warm.threads},
                        {"deadline_misses", r.deadlineMisses},
                        {"model_presses", r.presses},
                        {"events_sent", r.eventsSent},
                        {"events_lost", r.eventsLost}};
  return json::formatJson(j, json::Layout::Block);
}

void printTable(const SoakResult& r) {
  std::printf("imp bench soak: %llu frames, daemon configuration (no frame count, model running, %llu presses)\n",
              static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.presses));
  std::printf("  resident memory  %.2f MB after warm-up -> %.2f MB (%+.2f MB; target <= 1 MB)\n", r.warm.rssMb,
              r.end.rssMb, r.end.rssMb - r.warm.rssMb);
  std::printf("  descriptors      %ld -> %ld   threads %ld -> %ld\n", r.warm.fds, r.end.fds, r.warm.threads,
              r.end.threads);
  std::printf("  deadline misses  %llu   events sent %llu, lost %llu (target 0)\n",
              static_cast<unsigned long long>(r.deadlineMisses), static_cast<unsigned long long>(r.eventsSent),
              static_cast<unsigned long long>(r.eventsLost));
}

// The daemon's configuration for `args.frames` frames, a press every 1.5 s, the
// footprint taken after the warm-up and at the end.
Result<SoakResult> soak(const SoakBenchOptions& args, pipeline::LoopOptions& options, pipeline::Rig& rig) {
  options.stages.drawFrames = args.render;
  options.limits.frames = 0;  // as the daemon runs: the loop is ended from outside
  SoakResult r;
  const int press = options.behavior ? options.behavior->eventId("power").value_or(0) : -1;
  options.hooks.keepGoing = [&] { return r.frames < args.frames; };
  options.hooks.onFrame = [&](const pipeline::RunStats& stats, const tracking::TrackingResult*) {
    r.frames = stats.frames;
    if (r.frames == args.warmupFrames) r.warm = footprint();
    if (press >= 0 && r.frames % 45 == 0 && options.behavior->send(press)) ++r.presses;  // a press every 1.5 s
    if (r.frames % 5000 == 0)
      std::fprintf(stderr, "\rimp bench soak: %llu/%llu frames", static_cast<unsigned long long>(r.frames),
                   static_cast<unsigned long long>(args.frames));
  };
  pipeline::FrameLoop loop(rig, options);
  auto stats = loop.run();
  std::fprintf(stderr, "\n");
  if (!stats) return std::unexpected(stats.error());
  r.end = footprint();
  if (r.frames < args.warmupFrames) r.warm = r.end;
  r.deadlineMisses = stats->deadlineMisses;
  if (options.behavior) {
    const auto b = options.behavior->stats();
    r.eventsSent = b.eventsSent, r.eventsLost = b.eventsLost;
  }
  return r;
}

}  // namespace

Status runSoakBench(const SoakBenchOptions& args, const Composition& c) {
  auto config = config::loadRunConfig(args.config);
  if (!config) return std::unexpected(config.error());
  config::setPace(*config, "fast");
  if (auto s = config::useNullDisplay(*config); !s) return s;
  const std::string out = (std::filesystem::temp_directory_path() / ("imp-soak-" + std::to_string(getpid()))).string();
  Result<SoakResult> r = fail(ErrorCode::Internal, "bench soak: the run was not prepared");
  auto run = c.withRun(*config, out, [&](pipeline::Rig& rig, pipeline::LoopOptions& options) -> Status {
    r = soak(args, options, rig);
    if (!r) return std::unexpected(r.error());
    std::error_code ec;
    std::filesystem::remove_all(out, ec);
    return {};
  });
  if (!run) return run;
  if (args.json) std::printf("%s\n", soakJson(*r).c_str());
  else printTable(*r);
  return {};
}

}  // namespace imp::bench
