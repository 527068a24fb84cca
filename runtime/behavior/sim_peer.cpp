#include "runtime/behavior/sim_peer.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <algorithm>
#include <cstring>
#include <ctime>
#include <vector>

#include "hal/clock.hpp"
#include "runtime/behavior/fmu_simulation.hpp"
#include "runtime/behavior/json_lines.hpp"
#include "runtime/behavior/raw_codec.hpp"
#include "runtime/core/log.hpp"

namespace imp::behavior {

namespace {

int connectTo(const std::string& host, int port) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1) return -1;
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return -1;
  }
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return fd;
}

bool sendAll(int fd, const std::vector<std::uint8_t>& data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::send(fd, data.data() + done, data.size() - done, MSG_NOSIGNAL);
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void sleepUntil(TimestampNs t) {
  timespec ts{static_cast<time_t>(t / 1'000'000'000), static_cast<long>(t % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// One sim-peer run: the FMU bound to the config's events and states, and the wire
// format; serve() plays one connection, run() reconnects until the end.
class SimPeer {
 public:
  SimPeer(const BehaviorConfig& config, const SimPeerOptions& options, const std::atomic<bool>& stop)
      : config_(config), options_(options), stop_(stop), raw_(config.tcp.raw),
        json_(config.tcp.format == WireFormat::JsonLines), seq_(config.tcp.seqElement && !json_) {}

  Status open();
  Result<SimPeerStats> run();

 private:
  bool expired() const { return stop_.load() || (endNs_ != 0 && monotonicNowNs() >= endNs_); }
  bool sendState(int fd);
  Status applyEvents(bool& gotFrame);
  Status applyJsonLines(bool& gotFrame);
  Status applyRawFrames(bool& gotFrame);
  // Waits for events until the next step is due, applying every complete frame; false
  // when the connection closed.
  Result<bool> receiveUntil(int fd, TimestampNs next);
  Status serve(int fd);

  const BehaviorConfig& config_;
  const SimPeerOptions& options_;
  const std::atomic<bool>& stop_;
  const RawFormat raw_;
  const bool json_, seq_;
  std::unique_ptr<FmuSimulation> fmu_;
  std::vector<const ScalarVariable*> inputs_, outputs_;
  std::vector<std::string> eventNames_, stateNames_;
  std::vector<double> events_, state_;
  std::vector<std::uint8_t> rx_, tx_;
  TimestampNs endNs_ = 0;
  double lastSeq_ = 0;
  SimPeerStats stats_;
  std::shared_ptr<spdlog::logger> log_ = imp::log::get("behavior");
};

Status SimPeer::open() {
  if (config_.fmuPath.empty()) return fail(ErrorCode::InvalidArgument, config_.where + ": sim-peer needs `fmu`");
  if (config_.states.empty())
    return fail(ErrorCode::InvalidArgument, config_.where + ": sim-peer needs `states` (the element order)");
  FmuOptions fo;
  fo.instanceName = "sim-peer";
  auto opened = FmuSimulation::open(config_.fmuPath, fo);
  if (!opened) return std::unexpected(opened.error());
  fmu_ = std::move(*opened);
  for (const auto& e : config_.events) {
    auto v = fmu_->variable(e.variable);
    if (!v) return fail(ErrorCode::NotFound, e.where + ": " + v.error().message);
    inputs_.push_back(*v);
    eventNames_.push_back(e.event);
  }
  for (const auto& st : config_.states) {
    auto v = fmu_->variable(st.variable);
    if (!v) return fail(ErrorCode::NotFound, st.where + ": " + v.error().message);
    outputs_.push_back(*v);
    stateNames_.push_back(st.state);
  }
  fmu_->bindOutputs(outputs_);
  events_.assign(inputs_.size() + (seq_ ? 1 : 0), 0.0);
  state_.assign(outputs_.size() + (seq_ ? 1 : 0), 0.0);
  tx_.resize(raw_.frameBytes(state_.size()));
  return {};
}

bool SimPeer::sendState(int fd) {
  ++stats_.stateFrames;
  if (json_) {
    const std::string line = encodeJsonLine("state", static_cast<std::uint64_t>(lastSeq_), stateNames_,
                                            std::span<const double>(state_.data(), outputs_.size()));
    return sendAll(fd, std::vector<std::uint8_t>(line.begin(), line.end()));
  }
  if (seq_) state_.back() = lastSeq_;
  encodeFrame(raw_, state_, tx_.data());
  return sendAll(fd, tx_);
}

// jsonl: every complete line sets the named inputs; raw: every complete frame sets them all.
Status SimPeer::applyEvents(bool& gotFrame) { return json_ ? applyJsonLines(gotFrame) : applyRawFrames(gotFrame); }

Status SimPeer::applyJsonLines(bool& gotFrame) {
  std::size_t at = 0;
  for (;;) {
    const auto nl = std::find(rx_.begin() + static_cast<std::ptrdiff_t>(at), rx_.end(), '\n');
    if (nl == rx_.end()) break;
    const auto end = static_cast<std::size_t>(nl - rx_.begin());
    const std::string_view line(reinterpret_cast<const char*>(rx_.data() + at), end - at);
    at = end + 1;
    auto frame = parseJsonLine(line, "events");
    if (!frame) {
      log_->warn("sim-peer: malformed events line: {}", frame.error().message);
      continue;
    }
    ++stats_.eventFrames;
    for (const auto& [name, value] : frame->values)
      for (std::size_t k = 0; k < inputs_.size(); ++k)
        if (eventNames_[k] == name)
          if (auto s = fmu_->set(*inputs_[k], value); !s) return s;
    lastSeq_ = frame->seq.value_or(lastSeq_);
    gotFrame = true;
  }
  rx_.erase(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(at));
  if (rx_.size() > kMaxJsonLine) rx_.clear();  // an endless line: drop it
  return {};
}

Status SimPeer::applyRawFrames(bool& gotFrame) {
  const std::size_t eventBytes = raw_.frameBytes(events_.size());
  std::size_t at = 0;
  for (; rx_.size() - at >= eventBytes; at += eventBytes) {
    if (auto s = decodeFrame(raw_, rx_.data() + at, events_); !s) {
      log_->warn("sim-peer: malformed events frame: {}", s.error().message);
      continue;
    }
    ++stats_.eventFrames;
    for (std::size_t k = 0; k < inputs_.size(); ++k)
      if (auto s = fmu_->set(*inputs_[k], events_[k]); !s) return s;
    if (seq_) lastSeq_ = events_.back();
    gotFrame = true;
  }
  rx_.erase(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(at));
  return {};
}

Result<bool> SimPeer::receiveUntil(int fd, TimestampNs next) {
  for (;;) {
    const TimestampNs now = monotonicNowNs();
    const int waitMs = now >= next ? 0 : static_cast<int>((next - now) / 1'000'000);
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, waitMs) <= 0) return true;
    std::uint8_t buf[4096];
    const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
    if (n <= 0) {
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
      return false;
    }
    rx_.insert(rx_.end(), buf, buf + n);
    bool gotFrame = false;
    if (auto s = applyEvents(gotFrame); !s) return std::unexpected(s.error());
    if (gotFrame && options_.echo && !sendState(fd)) return false;
    if (monotonicNowNs() >= next) return true;
  }
}

// One connection: step the model in real time, send its state after every step.
Status SimPeer::serve(int fd) {
  rx_.clear();
  const TimestampNs stepNs = secondsToNs(config_.step);
  TimestampNs next = monotonicNowNs() + stepNs;
  while (!expired()) {
    auto open = receiveUntil(fd, next);
    if (!open) return std::unexpected(open.error());
    if (!*open) return {};
    sleepUntil(next);
    if (auto s = fmu_->step(config_.step); !s) return s;
    ++stats_.steps;
    if (auto s = fmu_->readOutputs(std::span<double>(state_.data(), outputs_.size())); !s) return s;
    if (!sendState(fd)) return {};
    next += stepNs;
    if (monotonicNowNs() - next > 10 * stepNs) next = monotonicNowNs() + stepNs;  // too late: drop real time
  }
  return {};
}

Result<SimPeerStats> SimPeer::run() {
  const std::string host = options_.host.empty() ? config_.tcp.bind : options_.host;
  const int port = options_.port != 0 ? options_.port : config_.tcp.port;
  endNs_ = options_.duration > 0 ? monotonicNowNs() + secondsToNs(options_.duration) : 0;
  while (!expired()) {
    if (stats_.connections > 0) sleepUntil(monotonicNowNs() + secondsToNs(options_.reconnectDelay));
    const int fd = connectTo(host, port);
    if (fd < 0) {
      if (stats_.connections == 0) sleepUntil(monotonicNowNs() + secondsToNs(options_.reconnectDelay));
      continue;  // the runtime may not listen yet: retry
    }
    ++stats_.connections;
    log_->info("sim-peer: connected to {}:{}", host, port);
    const Status served = serve(fd);
    ::close(fd);
    if (!served) return std::unexpected(served.error());
    if (!expired()) log_->info("sim-peer: disconnected; reconnecting");
  }
  stats_.lastEventSeq = static_cast<std::uint64_t>(lastSeq_);
  return stats_;
}

}  // namespace

Result<SimPeerStats> runSimPeer(const BehaviorConfig& config, const SimPeerOptions& options,
                                const std::atomic<bool>& stop) {
  SimPeer peer(config, options, stop);
  if (auto s = peer.open(); !s) return std::unexpected(s.error());
  return peer.run();
}

}  // namespace imp::behavior
