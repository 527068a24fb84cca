#include "runtime/behavior/behavior_bench.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

#include "runtime/behavior/fmu_behavior.hpp"
#include "runtime/behavior/fmu_simulation.hpp"
#include "runtime/behavior/sim_peer.hpp"
#include "runtime/behavior/tcp_behavior.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/sample_series.hpp"

namespace imp::behavior {

namespace {

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.samples = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  p.p50 = quantileOfSorted(v, 0.50);
  p.p99 = quantileOfSorted(v, 0.99);
  p.max = v.back();
  return p;
}

// Waits, as the frame loop would poll, until a snapshot reflects event `seq`; ms since `sentNs`.
Result<double> waitForSeq(Behavior& b, std::uint64_t seq, TimestampNs sentNs, StateSnapshot& snap,
                          TimestampNs timeoutNs = 2'000'000'000) {
  while (monotonicNowNs() - sentNs < timeoutNs) {
    if (b.latest(snap) && snap.lastEventSeq >= seq) return nsToSeconds(snap.publishedNs - sentNs) * 1e3;
    std::this_thread::yield();
  }
  const auto h = b.health();
  return fail(ErrorCode::Timeout, "event " + std::to_string(seq) + " not reflected in the state within 2 s (behaviour " +
                                      toString(h.state) + (h.reason.empty() ? "" : ": " + h.reason) + ")");
}

// The event to time: a `set` event if there is one (a knob), so repeating it changes nothing else.
int benchEvent(const BehaviorConfig& config) {
  for (std::size_t k = 0; k < config.events.size(); ++k)
    if (config.events[k].mode == EventMode::Set) return static_cast<int>(k);
  return 0;
}

// Milliseconds to the microsecond: finer would be timer noise.
json::Json ms(double v) { return json::fixed(v, 3); }

}  // namespace

std::string BehaviorBenchResult::toJson() const {
  auto pct = [](const Percentiles& p) -> json::Json {
    return {{"p50", ms(p.p50)}, {"p99", ms(p.p99)}, {"max", ms(p.max)}, {"samples", p.samples}};
  };
  // A step of these models takes microseconds: three significant digits, not three decimals.
  const Percentiles& st = fmuStepMs;
  const json::Json step = {{"p50", json::significant(st.p50, 3)}, {"p99", json::significant(st.p99, 3)},
                           {"max", json::significant(st.max, 3)}, {"samples", st.samples}};
  const json::Json j = {{"step_size_ms", ms(stepSizeMs)}, {"fmu_step_ms", step},
                        {"fmu_event_to_state_ms", pct(eventToStateMs)},
                        {"tcp_rtt_ms", pct(tcpRttMs)},  {"events_sent", eventsSent},
                        {"events_lost", eventsLost},    {"reconnects", reconnects}};
  return json::formatJson(j, json::Layout::Block) + "\n";
}

std::string BehaviorBenchResult::table() const {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "%-28s %10s %10s %10s   %s\n"
                "%-28s %10.5f %10.5f %10.5f   (fmi2DoStep alone, measured)\n"
                "%-28s %10.3f %10.3f %10.3f   p99 <= %.3f ms (one step + 1 ms)\n"
                "%-28s %10.3f %10.3f %10.3f   p99 <= 2 ms\n"
                "%-28s %10llu %21s   = 0 across a forced disconnect (%llu reconnects)\n"
                "(configured step %.3f ms; %llu events sent)\n",
                "measure [ms]", "p50", "p99", "max", "target", "FMU step computation", fmuStepMs.p50, fmuStepMs.p99,
                fmuStepMs.max, "FMU event -> state", eventToStateMs.p50,
                eventToStateMs.p99, eventToStateMs.max, stepSizeMs + 1.0, "TCP raw round trip", tcpRttMs.p50,
                tcpRttMs.p99, tcpRttMs.max, "events lost", static_cast<unsigned long long>(eventsLost), "",
                static_cast<unsigned long long>(reconnects), stepSizeMs, static_cast<unsigned long long>(eventsSent));
  return buf;
}

namespace {

using Say = std::function<void(const std::string&)>;

// fmi2DoStep alone, one configured step at a time, as fast as it goes.
Result<Percentiles> timeFmuSteps(const BehaviorConfig& cfg, int steps) {
  FmuOptions fo;
  fo.instanceName = "bench";
  auto fmu = FmuSimulation::open(cfg.fmuPath, fo);
  if (!fmu) return std::unexpected(fmu.error());
  std::vector<double> ms;
  ms.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    const TimestampNs t0 = monotonicNowNs();
    if (auto s = (*fmu)->step(cfg.step); !s) return std::unexpected(s.error());
    ms.push_back(nsToSeconds(monotonicNowNs() - t0) * 1e3);
  }
  return percentiles(std::move(ms));
}

// The FMU host in real time: events at random phases of the step, each timed until the
// state reflects it.
Status benchFmuHost(const BehaviorConfig& base, const BehaviorBenchOptions& options, int event, const Say& say,
                    BehaviorBenchResult& result) {
  BehaviorConfig cfg = base;
  cfg.kind = "fmu";
  auto b = FmuBehavior::create(cfg);
  if (!b) return std::unexpected(b.error());
  if (auto s = (*b)->start(); !s) return std::unexpected(s.error());
  std::mt19937 rng(5);
  std::uniform_int_distribution<long> phase(0, secondsToNs(cfg.step));
  StateSnapshot snap;
  std::vector<double> ms;
  for (int k = 0; k < options.fmuEvents; ++k) {
    std::this_thread::sleep_for(std::chrono::nanoseconds(phase(rng)));
    const TimestampNs t = monotonicNowNs();
    auto seq = (*b)->send(event, 30.0 * (k % 2), t);
    if (!seq) return std::unexpected(seq.error());
    auto lat = waitForSeq(**b, *seq, t, snap);
    if (!lat) return std::unexpected(lat.error());
    ms.push_back(*lat);
    if ((k + 1) % 50 == 0) say("fmu: " + std::to_string(k + 1) + "/" + std::to_string(options.fmuEvents) + " events");
  }
  result.eventToStateMs = percentiles(std::move(ms));
  const auto st = (*b)->stats();
  result.eventsSent += st.eventsSent;
  result.eventsLost += st.eventsLost;
  (*b)->stop();
  return {};
}

// The TCP link with the peer on loopback (it answers each events frame at once), then
// a forced disconnect with events raised while it lasts.
class TcpBench {
 public:
  TcpBench(const BehaviorConfig& base, const BehaviorBenchOptions& options, int event, const Say& say)
      : cfg_(base), options_(options), event_(event), say_(say) {
    cfg_.kind = "tcp";
    cfg_.tcp.bind = "127.0.0.1";
    cfg_.tcp.port = 0;
    cfg_.tcp.seqElement = true;
    if (cfg_.tcp.raw.type == ElementType::Uint8) cfg_.tcp.raw.type = ElementType::Double;
  }
  Status run(BehaviorBenchResult& result);

 private:
  Status connect();
  Status roundTrips(BehaviorBenchResult& result);
  void disconnectAndDeliver(BehaviorBenchResult& result);
  void finish() {
    stop_ = true;
    if (peer_.joinable()) peer_.join();
    if (link_) link_->stop();
  }

  BehaviorConfig cfg_;
  const BehaviorBenchOptions& options_;
  int event_;
  const Say& say_;
  std::unique_ptr<TcpBehavior> link_;
  std::atomic<bool> stop_{false};
  Result<SimPeerStats> peerResult_ = SimPeerStats{};
  std::thread peer_;
  StateSnapshot snap_;
};

Status TcpBench::connect() {
  auto link = TcpBehavior::create(cfg_);
  if (!link) return std::unexpected(link.error());
  link_ = std::move(*link);
  if (auto s = link_->start(); !s) return s;
  SimPeerOptions po;
  po.port = link_->port();
  po.echo = true;
  po.reconnectDelay = 0.2;
  peer_ = std::thread([this, po] { peerResult_ = runSimPeer(cfg_, po, stop_); });
  const TimestampNs waitStart = monotonicNowNs();
  while (link_->health().state != HealthState::Running && monotonicNowNs() - waitStart < 5'000'000'000)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (link_->health().state == HealthState::Running) return {};
  finish();
  if (!peerResult_) return std::unexpected(peerResult_.error());
  return fail(ErrorCode::Timeout, "the simulator peer did not connect within 5 s");
}

Status TcpBench::roundTrips(BehaviorBenchResult& result) {
  std::vector<double> ms;
  for (int k = 0; k < options_.tcpEvents; ++k) {
    const TimestampNs t = monotonicNowNs();
    auto seq = link_->send(event_, 30.0 * (k % 2), t);
    auto lat = seq ? waitForSeq(*link_, *seq, t, snap_) : Result<double>(std::unexpected(seq.error()));
    if (!lat) return std::unexpected(lat.error());
    ms.push_back(*lat);
    if ((k + 1) % 250 == 0)
      say_("tcp: " + std::to_string(k + 1) + "/" + std::to_string(options_.tcpEvents) + " round trips");
  }
  result.tcpRttMs = percentiles(std::move(ms));
  return {};
}

void TcpBench::disconnectAndDeliver(BehaviorBenchResult& result) {
  say_("tcp: forced disconnect, " + std::to_string(options_.disconnectEvents) + " events while it lasts");
  link_->forceDisconnect();
  const TimestampNs dropStart = monotonicNowNs();
  while (link_->health().state == HealthState::Running && monotonicNowNs() - dropStart < 2'000'000'000)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::uint64_t last = 0;
  for (int k = 0; k < options_.disconnectEvents; ++k)
    if (auto seq = link_->send(event_, 30.0 * (k % 2))) last = *seq;
  auto lat = waitForSeq(*link_, last, monotonicNowNs(), snap_, 5'000'000'000);
  const auto st = link_->stats();
  result.eventsSent += st.eventsSent;
  result.eventsLost += st.eventsLost + (lat ? 0 : static_cast<std::uint64_t>(options_.disconnectEvents));
}

Status TcpBench::run(BehaviorBenchResult& result) {
  if (auto s = connect(); !s) return s;
  if (auto s = roundTrips(result); !s) {
    finish();
    return s;
  }
  disconnectAndDeliver(result);
  finish();
  if (peerResult_) result.reconnects = peerResult_->connections > 0 ? peerResult_->connections - 1 : 0;
  return {};
}

}  // namespace

Result<BehaviorBenchResult> runBehaviorBench(const BehaviorConfig& base, const BehaviorBenchOptions& options) {
  if (base.events.empty()) return fail(ErrorCode::InvalidArgument, base.where + ": the benchmark needs `events`");
  if (base.states.empty()) return fail(ErrorCode::InvalidArgument, base.where + ": the benchmark needs `states`");
  if (base.fmuPath.empty()) return fail(ErrorCode::InvalidArgument, base.where + ": the benchmark needs `fmu`");
  const Say say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  BehaviorBenchResult result;
  result.stepSizeMs = base.step * 1e3;
  say("fmu: " + std::to_string(options.fmuSteps) + " steps timed alone");
  auto steps = timeFmuSteps(base, options.fmuSteps);
  if (!steps) return std::unexpected(steps.error());
  result.fmuStepMs = *steps;
  const int event = benchEvent(base);
  if (auto s = benchFmuHost(base, options, event, say, result); !s) return std::unexpected(s.error());
  TcpBench tcp(base, options, event, say);
  if (auto s = tcp.run(result); !s) return std::unexpected(s.error());
  return result;
}

}  // namespace imp::behavior
