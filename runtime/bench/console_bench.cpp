#include "runtime/bench/console_bench.hpp"

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>

#include "hal/clock.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/sample_series.hpp"

namespace imp::bench {
namespace {

struct Api {
  const ConsoleBenchOptions& o;
  Result<json::Json> get(const std::string& path) const {
    httplib::Client c(o.host, o.port);
    auto r = c.Get(path.c_str());
    if (!r) return fail(ErrorCode::Io, "console bench: GET " + path + ": no answer");
    return json::parseJson(r->body, "GET " + path);
  }
  Result<json::Json> post(const json::Json& request) const {
    httplib::Client c(o.host, o.port);
    c.set_read_timeout(15, 0);
    auto r = c.Post("/api/request", {{"X-IMP-Token", o.token}}, json::formatJson(request), "application/json");
    if (!r) return fail(ErrorCode::Io, "console bench: POST " + json::formatJson(request) + ": no answer");
    auto j = json::parseJson(r->body, "the console's reply");
    if (j && r->status != 200) return fail(ErrorCode::InvalidState, "console bench: " + j->value("error", r->body));
    return j;
  }
};

// VmRSS of /proc/PID/status in kB; 0 when it cannot be read (the daemon gone).
long residentKb(int pid) {
  std::FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/status").c_str(), "r");
  if (f == nullptr) return 0;
  char line[256];
  long kb = 0;
  while (std::fgets(line, sizeof line, f) != nullptr)
    if (std::sscanf(line, "VmRSS: %ld kB", &kb) == 1) break;
  std::fclose(f);
  return kb;
}

void sampleRss(const ConsoleBenchOptions& o, double sinceStartS, RssFigures& r) {
  if (o.daemonPid <= 0) return;
  const long kb = residentKb(o.daemonPid);
  r.maxKb = std::max(r.maxKb, kb);
  if (sinceStartS >= std::min(o.rssWarmupS, o.phaseS / 2) && r.afterWarmupKb == 0) r.afterWarmupKb = kb;
  r.endKb = kb;
}

// One observer: the live view counted frame by frame (its part boundaries), the event
// stream read for the bench's marks, each timed against the line's mono_ns.
class Observer {
 public:
  Observer(const ConsoleBenchOptions& o, std::atomic<bool>& stop) : o_(o), stop_(stop) {
    live_ = std::thread([this] { pullLive(); });
    events_ = std::thread([this] { pullEvents(); });
  }
  ObserverFigures finish() {
    live_.join();
    events_.join();
    ObserverFigures f;
    f.liveFrames = frames_;
    f.liveFps = frames_ > 1 ? static_cast<double>(frames_ - 1) / std::max(1e-9, nsToSeconds(lastFrame_ - firstFrame_)) : 0;
    f.marksSeen = latencies_.size();
    f.latencyP50Ms = quantile(latencies_, 0.5), f.latencyP99Ms = quantile(latencies_, 0.99);
    f.latencyMaxMs = latencies_.empty() ? 0 : *std::max_element(latencies_.begin(), latencies_.end());
    return f;
  }

 private:
  void pullLive() {
    httplib::Client c(o_.host, o_.port);
    std::string carry;
    c.Get("/api/live.mjpg", [&](const char* data, std::size_t n) {
      carry.append(data, n);
      for (std::size_t at; (at = carry.find("--impframe")) != std::string::npos; carry.erase(0, at + 10)) {
        const TimestampNs now = monotonicNowNs();
        if (frames_++ == 0) firstFrame_ = now;
        lastFrame_ = now;
      }
      if (carry.size() > 16) carry.erase(0, carry.size() - 16);
      return !stop_;
    });
  }
  void pullEvents() {
    httplib::Client c(o_.host, o_.port);
    std::string carry;
    c.Get("/api/events", [&](const char* data, std::size_t n) {
      const TimestampNs now = monotonicNowNs();
      carry.append(data, n);
      for (std::size_t nl; (nl = carry.find('\n')) != std::string::npos; carry.erase(0, nl + 1)) {
        if (carry.rfind("data: {", 0) != 0) continue;
        auto line = json::parseJson(std::string_view(carry).substr(6, nl - 6), "event");
        if (line && line->value("kind", "") == "mark" && line->value("note", "").rfind("bench ", 0) == 0)
          latencies_.push_back(nsToSeconds(now - (*line)["mono_ns"].get<TimestampNs>()) * 1e3);
      }
      return !stop_;
    });
  }

  const ConsoleBenchOptions& o_;
  std::atomic<bool>& stop_;
  std::thread live_, events_;
  std::uint64_t frames_ = 0;
  TimestampNs firstFrame_ = 0, lastFrame_ = 0;
  std::vector<double> latencies_;
};

// After a reload: the daemon's run number moves on and the new pipeline has shown frames.
Status freshPipeline(const Api& api) {
  auto before = api.get("/api/status");
  if (!before) return std::unexpected(before.error());
  if (auto r = api.post({{"cmd", "reload"}}); !r) return std::unexpected(r.error());
  for (int i = 0; i < 600; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    auto s = api.get("/api/status");
    if (s && s->value("run", 0) > before->value("run", 0) && s->value("state", "") == "running" && s->value("fps", 0.0) > 0)
      return {};
  }
  return fail(ErrorCode::Timeout, "console bench: the reloaded pipeline did not run within 60 s");
}

}  // namespace

Result<ConsolePhase> runConsolePhase(const ConsoleBenchOptions& o, int observers, const std::string& participant) {
  const Api api{o};
  if (auto s = freshPipeline(api); !s) return std::unexpected(s.error());
  if (auto r = api.post({{"cmd", "start-session"}, {"name", participant}, {"group", "A"}}); !r) return std::unexpected(r.error());
  if (auto r = api.post({{"cmd", "next-task"}}); !r) return std::unexpected(r.error());
  std::atomic<bool> stop{false};
  std::vector<std::unique_ptr<Observer>> clients;
  for (int i = 0; i < observers; ++i) clients.push_back(std::make_unique<Observer>(o, stop));
  ConsolePhase phase;
  phase.observers = observers;
  // Connected before the first mark: a line a page gets as backlog is no measure of the push.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const TimestampNs start = monotonicNowNs();
  TimestampNs lastReport = start;
  while (nsToSeconds(monotonicNowNs() - start) < o.phaseS) {
    if (api.post({{"cmd", "mark"}, {"note", "bench " + std::to_string(phase.marksPut)}})) ++phase.marksPut;
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(o.markEveryS * 1000)));
    sampleRss(o, nsToSeconds(monotonicNowNs() - start), phase.rss);
    if (nsToSeconds(monotonicNowNs() - lastReport) >= 60) {  // an hour's phase says how far it is
      lastReport = monotonicNowNs();
      std::fprintf(stderr, "bench console: %.0f of %.0f s, daemon RSS %ld kB\n", nsToSeconds(lastReport - start), o.phaseS,
                   phase.rss.endKb);
    }
  }
  phase.seconds = nsToSeconds(monotonicNowNs() - start);
  auto status = api.get("/api/status");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last marks reach the pages
  stop = true;
  for (auto& c : clients) phase.clients.push_back(c->finish());
  if (auto r = api.post({{"cmd", "stop-session"}}); !r) return std::unexpected(r.error());
  if (!status) return std::unexpected(status.error());
  phase.deadlineMisses = status->value("deadline_misses", 0ull);
  phase.frameDeadlineMisses = status->value("frame_deadline_misses", 0ull);
  phase.cpuP99Ms = status->value("cpu_frame_ms_p99", 0.0);
  phase.fps = status->value("fps", 0.0);
  phase.frames = status->value("run_frames", 0ull);
  return phase;
}

namespace {

json::Json phaseJson(const ConsolePhase& p) {
  json::Json clients = json::Json::array();
  for (const ObserverFigures& c : p.clients)
    clients.push_back({{"live_fps", json::fixed(c.liveFps, 2)},
                       {"live_frames", c.liveFrames},
                       {"marks_seen", c.marksSeen},
                       {"line_latency_ms", {{"p50", json::fixed(c.latencyP50Ms, 1)}, {"p99", json::fixed(c.latencyP99Ms, 1)},
                                            {"max", json::fixed(c.latencyMaxMs, 1)}}}});
  return {{"observers", p.observers},     {"seconds", json::fixed(p.seconds, 2)}, {"frames", p.frames},
          {"fps", json::fixed(p.fps, 2)}, {"deadline_misses", p.deadlineMisses},  {"frame_deadline_misses", p.frameDeadlineMisses},
          {"cpu_frame_ms_p99", json::fixed(p.cpuP99Ms, 3)}, {"marks_put", p.marksPut}, {"clients", clients},
          {"rss_kb", {{"after_warmup", p.rss.afterWarmupKb}, {"end", p.rss.endKb}, {"max", p.rss.maxKb},
                      {"growth", p.rss.growthKb()}}}};
}

struct Verdict {
  double cpuP99DeltaMs = 0, minFps = 0, maxLatencyMs = 0;
  std::int64_t missesDelta = 0;
  bool allMarksSeen = true;
};

Verdict verdictOf(const ConsolePhase& none, const ConsolePhase& watched) {
  Verdict v;
  v.cpuP99DeltaMs = watched.cpuP99Ms - none.cpuP99Ms;
  v.missesDelta = static_cast<std::int64_t>(watched.deadlineMisses) - static_cast<std::int64_t>(none.deadlineMisses);
  v.minFps = watched.clients.empty() ? 0 : 1e9;
  for (const ObserverFigures& c : watched.clients) {
    v.minFps = std::min(v.minFps, c.liveFps);
    v.maxLatencyMs = std::max(v.maxLatencyMs, c.latencyMaxMs);
    v.allMarksSeen = v.allMarksSeen && c.marksSeen == watched.marksPut;
  }
  return v;
}

}  // namespace

std::string consoleBenchJson(const ConsolePhase& none, const ConsolePhase& watched) {
  const Verdict v = verdictOf(none, watched);
  json::Json j = {{"no_observers", phaseJson(none)},
                  {"observers", phaseJson(watched)},
                  {"cpu_frame_ms_p99_delta", json::fixed(v.cpuP99DeltaMs, 3)},
                  {"deadline_misses_delta", v.missesDelta},
                  {"live_fps_min", json::fixed(v.minFps, 2)},
                  {"line_latency_ms_max", json::fixed(v.maxLatencyMs, 1)},
                  {"every_mark_on_every_page", v.allMarksSeen},
                  {"targets", {{"cpu_p99_within_0_3_ms", std::fabs(v.cpuP99DeltaMs) <= 0.3},
                               {"live_fps_at_least_10", v.minFps >= 10},
                               {"line_latency_at_most_200_ms", v.allMarksSeen && v.maxLatencyMs <= 200},
                               // Only an hour's phase answers the target; a shorter one says so.
                               {"rss_growth_at_most_1_mb_over_an_hour",
                                watched.seconds >= 3600 ? json::Json(watched.rss.growthKb() <= 1024) : json::Json(nullptr)}}}};
  return json::formatJson(j, json::Layout::Block) + "\n";
}

std::string consoleBenchTable(const ConsolePhase& none, const ConsolePhase& watched) {
  const Verdict v = verdictOf(none, watched);
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "bench console: %d observers (live view + events) for %.0f s vs none for %.0f s, same daemon\n"
                "  %-22s %12s %12s\n  %-22s %12.3f %12.3f  (delta %+.3f ms, target +-0.3)\n"
                "  %-22s %12llu %12llu  (delta %+lld)\n  %-22s %12.2f %12.2f\n"
                "  live view fps, slowest observer: %.2f (target >= 10)\n"
                "  timeline line latency, worst page: %.1f ms (target <= 200)%s\n"
                "  daemon RSS growth after warm-up, observed phase: %+ld kB over %.0f s (target <= 1024 kB over an hour)\n",
                watched.observers, watched.seconds, none.seconds, "", "none", "observers", "CPU frame p99 ms", none.cpuP99Ms,
                watched.cpuP99Ms, v.cpuP99DeltaMs, "deadline misses", static_cast<unsigned long long>(none.deadlineMisses),
                static_cast<unsigned long long>(watched.deadlineMisses), static_cast<long long>(v.missesDelta), "fps",
                none.fps, watched.fps, v.minFps, v.maxLatencyMs, v.allMarksSeen ? "" : "; SOME MARKS NEVER ARRIVED",
                watched.rss.growthKb(), watched.seconds);
  return buf;
}

}  // namespace imp::bench
