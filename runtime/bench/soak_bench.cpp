#include "runtime/bench/soak_bench.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <filesystem>
#include <iostream>
#include <string>

#include "runtime/bench/soak_samples.hpp"
#include "runtime/bench/soak_session.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/run_config.hpp"
#include "runtime/pipeline/frame_loop.hpp"

namespace imp::bench {
namespace {

struct SoakResult {
  std::uint64_t frames = 0, deadlineMisses = 0;
  std::uint64_t pressesAsked = 0, pressesRefused = 0;  // what the soak sent, and what send() refused
  behavior::BehaviorStats model;                        // what the model says became of them
  SoakSamples samples;
  std::optional<SoakSessionFigures> session;
};

json::Json nullable(std::optional<double> x, int places) { return x ? json::fixed(*x, places) : json::Json(nullptr); }

std::string soakJson(const SoakResult& r) {
  const Footprint growth = r.samples.growth();
  const auto& s = r.samples.samples();
  const std::int64_t unaccounted = static_cast<std::int64_t>(r.model.eventsSent) -
                                   static_cast<std::int64_t>(r.model.eventsDelivered + r.model.eventsLost);
  const json::Json j = {{"frames", r.frames},
                        {"samples", s.size()},
                        {"rss_mb", {{"after_warmup", s.empty() ? json::Json(nullptr) : json::fixed(s.front().at.rssMb, 2)},
                                    {"end", s.empty() ? json::Json(nullptr) : json::fixed(s.back().at.rssMb, 2)}}},
                        {"rss_growth_mb", json::fixed(growth.rssMb, 2)},
                        {"rss_slope_mb_per_100k_frames", nullable(r.samples.rssSlopeMbPer100k(), 3)},
                        {"fd_growth", growth.fds},
                        {"threads_growth", growth.threads},
                        {"deadline_misses", r.deadlineMisses},
                        {"presses_asked", r.pressesAsked},
                        {"presses_refused", r.pressesRefused},
                        {"model_presses", r.pressesAsked - r.pressesRefused},
                        {"events_sent", r.model.eventsSent},
                        {"events_delivered", r.model.eventsDelivered},
                        {"events_lost", r.model.eventsLost},
                        {"events_unaccounted", unaccounted},
                        {"session", r.session ? soakSessionJson(*r.session) : json::Json(nullptr)}};
  return json::formatJson(j, json::Layout::Block);
}

void printTable(const SoakResult& r) {
  const Footprint growth = r.samples.growth();
  const auto& s = r.samples.samples();
  std::printf("imp bench soak: %llu frames, daemon configuration (no frame count, model running), %zu samples in the loop\n",
              static_cast<unsigned long long>(r.frames), s.size());
  if (!s.empty())
    std::printf("  resident memory  %.2f MB after warm-up -> %.2f MB (%+.2f MB; target <= 1 MB)\n", s.front().at.rssMb,
                s.back().at.rssMb, growth.rssMb);
  if (auto slope = r.samples.rssSlopeMbPer100k()) std::printf("  slope            %+.3f MB per 100k frames\n", *slope);
  std::printf("  descriptors      %+ld   threads %+ld\n", growth.fds, growth.threads);
  std::printf("  presses          %llu asked, %llu refused; the model: %llu sent, %llu delivered, %llu lost (target 0)\n",
              static_cast<unsigned long long>(r.pressesAsked), static_cast<unsigned long long>(r.pressesRefused),
              static_cast<unsigned long long>(r.model.eventsSent), static_cast<unsigned long long>(r.model.eventsDelivered),
              static_cast<unsigned long long>(r.model.eventsLost));
  std::printf("  deadline misses  %llu\n", static_cast<unsigned long long>(r.deadlineMisses));
  if (r.session)
    std::printf("  session          %llu frames counted; status %llu asked, %llu answered, %llu failed\n",
                static_cast<unsigned long long>(r.session->sessionFrames), static_cast<unsigned long long>(r.session->requests),
                static_cast<unsigned long long>(r.session->replies), static_cast<unsigned long long>(r.session->errors));
}

// The model's account of the presses once the last ones had time to arrive (up to 2 s).
behavior::BehaviorStats settledStats(behavior::Behavior& model) {
  behavior::BehaviorStats b = model.stats();
  for (int i = 0; i < 200 && b.eventsDelivered + b.eventsLost < b.eventsSent; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    b = model.stats();
  }
  return b;
}

// The daemon's configuration for `args.frames` frames, a press every 1.5 s (none in the last
// 100 frames, so every one can arrive), the footprint sampled in the running loop from the
// end of the warm-up on.
Result<SoakResult> soak(const SoakBenchOptions& args, pipeline::LoopOptions& options, pipeline::Rig& rig,
                        SoakSession* session) {
  options.stages.drawFrames = args.render;
  options.limits.frames = 0;  // as the daemon runs: the loop is ended from outside
  SoakResult r;
  const int press = options.behavior ? options.behavior->eventId("power").value_or(0) : -1;
  const std::uint64_t every = std::max<std::uint64_t>(100, (args.frames - std::min(args.frames, args.warmupFrames)) / 50);
  options.hooks.keepGoing = [&] { return r.frames < args.frames; };
  options.hooks.onFrame = [&](const pipeline::RunStats& stats, const tracking::TrackingResult*) {
    r.frames = stats.frames;
    if (session != nullptr) session->count(stats.frames, stats.switchEvents, stats.encoderEvents);
    const bool sampled = r.frames >= args.warmupFrames && (r.frames - args.warmupFrames) % every == 0;
    if (sampled || r.frames == args.frames) r.samples.add(r.frames, processFootprint());
    if (press >= 0 && r.frames % 45 == 0 && r.frames + 100 < args.frames) {  // a press every 1.5 s
      ++r.pressesAsked;
      if (!options.behavior->send(press)) ++r.pressesRefused;
    }
    if (r.frames % 5000 == 0)
      std::fprintf(stderr, "\rimp bench soak: %llu/%llu frames", static_cast<unsigned long long>(r.frames),
                   static_cast<unsigned long long>(args.frames));
  };
  if (session != nullptr) session->feed(options);
  pipeline::FrameLoop loop(rig, options);
  auto stats = loop.run();
  std::fprintf(stderr, "\n");
  if (!stats) return std::unexpected(stats.error());
  r.deadlineMisses = stats->deadlineMisses;
  if (options.behavior) r.model = settledStats(*options.behavior);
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
    std::unique_ptr<SoakSession> session;
    if (args.session) {
      auto opened = SoakSession::open(args.config, out + "/daemon");
      if (!opened) return std::unexpected(opened.error());
      session = std::move(*opened);
    }
    r = soak(args, options, rig, session.get());
    if (!r) return std::unexpected(r.error());
    if (session) {
      auto figures = session->finish();
      if (!figures) return std::unexpected(figures.error());
      r->session = *figures;
    }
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
