#include "runtime/behavior/behavior_bench.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

#include "runtime/behavior/fmu_behavior.hpp"
#include "runtime/behavior/sim_peer.hpp"
#include "runtime/behavior/tcp_behavior.hpp"
#include "runtime/core/json.hpp"

namespace imp::behavior {

namespace {

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.samples = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]; };
  p.p50 = at(0.50);
  p.p99 = at(0.99);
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
  const json::Json j = {{"fmu_step_ms", ms(fmuStepMs)}, {"fmu_event_to_state_ms", pct(eventToStateMs)},
                        {"tcp_rtt_ms", pct(tcpRttMs)},  {"events_sent", eventsSent},
                        {"events_lost", eventsLost},    {"reconnects", reconnects}};
  return json::formatJson(j, json::Layout::Block) + "\n";
}

std::string BehaviorBenchResult::table() const {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "%-28s %10s %10s %10s   %s\n"
                "%-28s %10.3f %10.3f %10.3f   p99 <= %.3f ms (one step + 1 ms)\n"
                "%-28s %10.3f %10.3f %10.3f   p99 <= 2 ms\n"
                "%-28s %10llu %21s   = 0 across a forced disconnect (%llu reconnects)\n"
                "(step %.3f ms; %llu events sent)\n",
                "measure [ms]", "p50", "p99", "max", "target", "FMU event -> state", eventToStateMs.p50,
                eventToStateMs.p99, eventToStateMs.max, fmuStepMs + 1.0, "TCP raw round trip", tcpRttMs.p50,
                tcpRttMs.p99, tcpRttMs.max, "events lost", static_cast<unsigned long long>(eventsLost), "",
                static_cast<unsigned long long>(reconnects), fmuStepMs, static_cast<unsigned long long>(eventsSent));
  return buf;
}

Result<BehaviorBenchResult> runBehaviorBench(const BehaviorConfig& base, const BehaviorBenchOptions& options) {
  if (base.events.empty()) return fail(ErrorCode::InvalidArgument, base.where + ": the benchmark needs `events`");
  if (base.states.empty()) return fail(ErrorCode::InvalidArgument, base.where + ": the benchmark needs `states`");
  if (base.fmuPath.empty()) return fail(ErrorCode::InvalidArgument, base.where + ": the benchmark needs `fmu`");
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  BehaviorBenchResult result;
  result.fmuStepMs = base.step * 1e3;
  const int event = benchEvent(base);
  std::mt19937 rng(5);
  StateSnapshot snap;

  // 1. The FMU host in real time: events at random phases of the step.
  {
    BehaviorConfig cfg = base;
    cfg.kind = "fmu";
    auto b = FmuBehavior::create(cfg);
    if (!b) return std::unexpected(b.error());
    if (auto s = (*b)->start(); !s) return std::unexpected(s.error());
    std::uniform_int_distribution<long> phase(0, secondsToNs(cfg.step));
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
  }

  // 2. The TCP link with the peer answering each events frame at once (echo), then a forced
  // disconnect with events raised while it lasts.
  {
    BehaviorConfig cfg = base;
    cfg.kind = "tcp";
    cfg.tcp.bind = "127.0.0.1";
    cfg.tcp.port = 0;
    cfg.tcp.seqElement = true;
    if (cfg.tcp.raw.type == ElementType::Uint8) cfg.tcp.raw.type = ElementType::Double;
    auto link = TcpBehavior::create(cfg);
    if (!link) return std::unexpected(link.error());
    TcpBehavior& b = **link;
    if (auto s = b.start(); !s) return std::unexpected(s.error());
    std::atomic<bool> stop{false};
    SimPeerOptions po;
    po.port = b.port();
    po.echo = true;
    po.reconnectDelay = 0.2;
    Result<SimPeerStats> peerResult = SimPeerStats{};
    std::thread peer([&] { peerResult = runSimPeer(cfg, po, stop); });
    auto finish = [&]() {
      stop = true;
      peer.join();
      b.stop();
    };
    const TimestampNs waitStart = monotonicNowNs();
    while (b.health().state != HealthState::Running && monotonicNowNs() - waitStart < 5'000'000'000)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (b.health().state != HealthState::Running) {
      finish();
      if (!peerResult) return std::unexpected(peerResult.error());
      return fail(ErrorCode::Timeout, "the simulator peer did not connect within 5 s");
    }
    std::vector<double> ms;
    for (int k = 0; k < options.tcpEvents; ++k) {
      const TimestampNs t = monotonicNowNs();
      auto seq = b.send(event, 30.0 * (k % 2), t);
      auto lat = seq ? waitForSeq(b, *seq, t, snap) : Result<double>(std::unexpected(seq.error()));
      if (!lat) {
        finish();
        return std::unexpected(lat.error());
      }
      ms.push_back(*lat);
      if ((k + 1) % 250 == 0) say("tcp: " + std::to_string(k + 1) + "/" + std::to_string(options.tcpEvents) + " round trips");
    }
    result.tcpRttMs = percentiles(std::move(ms));

    say("tcp: forced disconnect, " + std::to_string(options.disconnectEvents) + " events while it lasts");
    b.forceDisconnect();
    const TimestampNs dropStart = monotonicNowNs();
    while (b.health().state == HealthState::Running && monotonicNowNs() - dropStart < 2'000'000'000)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::uint64_t last = 0;
    for (int k = 0; k < options.disconnectEvents; ++k) {
      auto seq = b.send(event, 30.0 * (k % 2));
      if (seq) last = *seq;
    }
    auto lat = waitForSeq(b, last, monotonicNowNs(), snap, 5'000'000'000);
    const auto st = b.stats();
    result.eventsSent += st.eventsSent;
    result.eventsLost += st.eventsLost + (lat ? 0 : static_cast<std::uint64_t>(options.disconnectEvents));
    finish();
    if (peerResult) result.reconnects = peerResult->connections > 0 ? peerResult->connections - 1 : 0;
  }
  return result;
}

}  // namespace imp::behavior
