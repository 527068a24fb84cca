// The fault matrix's rows for the product's behaviour model: an FMU step that fails or
// crashes (the model marked failed, the station alive, later presses refused and counted),
// and the live model's TCP peer killed and started again while presses are made.
#include <sys/socket.h>
#include <netinet/in.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include "runtime/faults/fault_cases.hpp"
#include "runtime/faults/fault_loop.hpp"
#include "runtime/behavior/sim_peer.hpp"
#include "hal/clock.hpp"

namespace imp::faults {
namespace {

double msSince(TimestampNs t) { return static_cast<double>(monotonicNowNs() - t) * 1e-6; }

// A loopback port nobody listens on now (the link binds it a moment later).
int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  int port = 0;
  if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0)
    port = ntohs(addr.sin_port);
  if (fd >= 0) ::close(fd);
  return port;
}

}  // namespace

FaultRow fmuStepFault(const FaultParts& parts, const ParamNode& base, const std::string& kind) {
  constexpr double kAtS = 0.5;
  ParamNode config = base;
  FaultRow row{.name = "fmu_step_" + kind};
  if (auto s = setYaml(config, {"prototype", "behavior", "inject_fault"}, "{step: " + kind + ", at_s: 0.5}"); !s)
    return {.name = row.name, .detail = s.error().message};
  // From the model's last good step (its publish time) to the frame that shows it ended.
  TimestampNs lastGoodStep = 0;
  double seenMs = -1;
  std::uint64_t framesAfter = 0;
  behavior::StateSnapshot snapshot;
  const TimestampNs started = monotonicNowNs();
  LoopPlan plan;
  plan.frames = 0;
  plan.onFrame = [&](const FrameSeen&, const pipeline::RunStats&, behavior::Behavior* model) {
    if (model == nullptr) return false;
    if (seenMs < 0 && model->health().state != behavior::HealthState::Running) {
      if (model->latest(snapshot)) lastGoodStep = snapshot.publishedNs;
      seenMs = lastGoodStep != 0 ? static_cast<double>(monotonicNowNs() - lastGoodStep) * 1e-6 : -1;
      if (seenMs < 0) seenMs = 0;
    }
    if (seenMs >= 0) ++framesAfter;
    return framesAfter < 150 && msSince(started) < 30e3;  // the loop goes on well past the fault
  };
  const LoopOutcome o = runFaultLoop(parts, config, plan);
  if (!o.error.empty()) return {.name = row.name, .detail = "the run failed: " + o.error};
  const bool ended = o.hasBehavior && o.health.state != behavior::HealthState::Running;
  row.recovered = ended && framesAfter >= 150 && o.eventsLost() == 0;
  row.recoveryMs = seenMs >= 0 ? seenMs : 0;
  row.clock = "wall";
  row.eventsLost = o.eventsLost();
  row.detail = std::string("model ") + behavior::toString(o.health.state) + " (" + o.health.reason + "); " +
               std::to_string(framesAfter) + " frames after it, " + std::to_string(o.stats.behaviorEventsRefused) +
               " presses refused and counted";
  return row;
}

FaultRow tcpPeerRestart(const FaultParts& parts, const ParamNode& base) {
  constexpr double kKillS = 2.8, kRestartS = 3.6;  // camera time; the presses at 3.0 and 3.5 s fall between
  ParamNode config = base;
  const int port = freePort();
  FaultRow row{.name = "tcp_peer_killed_restarted"};
  if (auto s = setYaml(config, {"prototype", "behavior", "kind"}, "tcp"); !s) return {.name = row.name, .detail = s.error().message};
  if (auto s = setYaml(config, {"prototype", "behavior", "tcp", "port"}, std::to_string(port)); !s)
    return {.name = row.name, .detail = s.error().message};
  // Each frame carries the last event's sequence number, so the peer counts what reached it.
  if (auto s = setYaml(config, {"prototype", "behavior", "tcp", "seq_element"}, "true"); !s)
    return {.name = row.name, .detail = s.error().message};
  auto section = config.atPath({"prototype", "behavior"});
  auto link = section ? behavior::parseBehaviorConfig(**section) : Result<behavior::BehaviorConfig>(std::unexpected(section.error()));
  if (!link) return {.name = row.name, .detail = link.error().message};

  std::atomic<bool> stopFirst{false}, stopSecond{false};
  std::uint64_t peerSeq[2] = {0, 0};  // the last event each peer applied, on its side of the socket
  auto peer = [&](std::atomic<bool>& stop, std::uint64_t& seq) {
    if (auto st = behavior::runSimPeer(*link, {}, stop)) seq = st->lastEventSeq;
  };
  std::thread first([&] { peer(stopFirst, peerSeq[0]); }), second;
  TimestampNs restartedAt = 0;
  double reconnectMs = -1;
  LoopPlan plan;
  plan.frames = 180;
  plan.pace = "realtime";  // the peer's model steps in real time
  plan.onFrame = [&](const FrameSeen& f, const pipeline::RunStats&, behavior::Behavior* model) {
    if (f.timeS >= kKillS && !stopFirst) stopFirst = true;
    if (f.timeS >= kRestartS && !second.joinable()) {
      restartedAt = monotonicNowNs();
      second = std::thread([&] { peer(stopSecond, peerSeq[1]); });
    }
    if (restartedAt != 0 && reconnectMs < 0 && model && model->stats().connections >= 2) reconnectMs = msSince(restartedAt);
    return true;
  };
  const LoopOutcome o = runFaultLoop(parts, config, plan);
  stopFirst = stopSecond = true;
  first.join();
  if (second.joinable()) second.join();
  if (!o.error.empty()) return {.name = row.name, .detail = "the run failed: " + o.error};
  // Delivered means received: the restarted peer applied the last event the loop sent.
  const std::uint64_t peerSeen = std::max(peerSeq[0], peerSeq[1]);
  row.recovered = reconnectMs >= 0 && o.behavior.eventsLost == 0 && o.behavior.eventsSent > 0 &&
                  peerSeen == o.behavior.eventsSent;
  row.recoveryMs = reconnectMs >= 0 ? reconnectMs : 0;
  row.clock = "wall";
  row.eventsLost = o.eventsLost();
  row.detail = "peer killed at 2.8 s, started again at 3.6 s: " + std::to_string(o.behavior.connections) +
               " connections, " + std::to_string(o.behavior.eventsSent) + " events sent, " +
               std::to_string(o.behavior.eventsDelivered) + " written to the socket, the peer applied events up to #" +
               std::to_string(peerSeen);
  return row;
}

}  // namespace imp::faults
