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

}  // namespace

Result<SimPeerStats> runSimPeer(const BehaviorConfig& config, const SimPeerOptions& options,
                                const std::atomic<bool>& stop) {
  auto log = imp::log::get("behavior");
  if (config.fmuPath.empty()) return fail(ErrorCode::InvalidArgument, config.where + ": sim-peer needs `fmu`");
  if (config.states.empty())
    return fail(ErrorCode::InvalidArgument, config.where + ": sim-peer needs `states` (the element order)");
  FmuOptions fo;
  fo.instanceName = "sim-peer";
  auto opened = FmuSimulation::open(config.fmuPath, fo);
  if (!opened) return std::unexpected(opened.error());
  FmuSimulation& fmu = **opened;
  std::vector<const ScalarVariable*> inputs, outputs;
  for (const auto& e : config.events) {
    auto v = fmu.variable(e.variable);
    if (!v) return fail(ErrorCode::NotFound, e.where + ": " + v.error().message);
    inputs.push_back(*v);
  }
  for (const auto& s : config.states) {
    auto v = fmu.variable(s.variable);
    if (!v) return fail(ErrorCode::NotFound, s.where + ": " + v.error().message);
    outputs.push_back(*v);
  }
  fmu.bindOutputs(outputs);

  const RawFormat raw = config.tcp.raw;
  const bool json = config.tcp.format == WireFormat::JsonLines;
  const bool seq = config.tcp.seqElement && !json;
  std::vector<std::string> eventNames, stateNames;
  for (const auto& e : config.events) eventNames.push_back(e.event);
  for (const auto& s : config.states) stateNames.push_back(s.state);
  std::vector<double> events(inputs.size() + (seq ? 1 : 0)), state(outputs.size() + (seq ? 1 : 0), 0.0);
  std::vector<std::uint8_t> rx, tx(raw.frameBytes(state.size()));
  const std::size_t eventBytes = raw.frameBytes(events.size());
  const std::string host = options.host.empty() ? config.tcp.bind : options.host;
  const int port = options.port != 0 ? options.port : config.tcp.port;
  const TimestampNs stepNs = secondsToNs(config.step);
  const TimestampNs endNs = options.duration > 0 ? monotonicNowNs() + secondsToNs(options.duration) : 0;
  double lastSeq = 0;
  SimPeerStats stats;

  auto sendState = [&](int fd) {
    ++stats.stateFrames;
    if (json) {
      const std::string line = encodeJsonLine("state", static_cast<std::uint64_t>(lastSeq), stateNames,
                                              std::span<const double>(state.data(), outputs.size()));
      return sendAll(fd, std::vector<std::uint8_t>(line.begin(), line.end()));
    }
    if (seq) state.back() = lastSeq;
    encodeFrame(raw, state, tx.data());
    return sendAll(fd, tx);
  };
  // jsonl: every complete line sets the named inputs; raw: every complete frame sets them all.
  auto applyEvents = [&](bool& gotFrame) -> Status {
    if (json) {
      std::size_t at = 0;
      for (;;) {
        const auto nl = std::find(rx.begin() + static_cast<std::ptrdiff_t>(at), rx.end(), '\n');
        if (nl == rx.end()) break;
        const auto end = static_cast<std::size_t>(nl - rx.begin());
        const std::string_view line(reinterpret_cast<const char*>(rx.data() + at), end - at);
        at = end + 1;
        auto frame = parseJsonLine(line, "events");
        if (!frame) {
          log->warn("sim-peer: malformed events line: {}", frame.error().message);
          continue;
        }
        ++stats.eventFrames;
        for (const auto& [name, value] : frame->values)
          for (std::size_t k = 0; k < inputs.size(); ++k)
            if (eventNames[k] == name)
              if (auto s = fmu.set(*inputs[k], value); !s) return s;
        lastSeq = frame->seq.value_or(lastSeq);
        gotFrame = true;
      }
      rx.erase(rx.begin(), rx.begin() + static_cast<std::ptrdiff_t>(at));
      return {};
    }
    std::size_t at = 0;
    for (; rx.size() - at >= eventBytes; at += eventBytes) {
      if (auto s = decodeFrame(raw, rx.data() + at, events); !s) {
        log->warn("sim-peer: malformed events frame: {}", s.error().message);
        continue;
      }
      ++stats.eventFrames;
      for (std::size_t k = 0; k < inputs.size(); ++k)
        if (auto s = fmu.set(*inputs[k], events[k]); !s) return s;
      if (seq) lastSeq = events.back();
      gotFrame = true;
    }
    rx.erase(rx.begin(), rx.begin() + static_cast<std::ptrdiff_t>(at));
    return {};
  };
  auto expired = [&] { return stop.load() || (endNs != 0 && monotonicNowNs() >= endNs); };

  while (!expired()) {
    if (stats.connections > 0) sleepUntil(monotonicNowNs() + secondsToNs(options.reconnectDelay));
    const int fd = connectTo(host, port);
    if (fd < 0) {
      if (stats.connections == 0) sleepUntil(monotonicNowNs() + secondsToNs(options.reconnectDelay));
      continue;  // the runtime may not listen yet: retry
    }
    ++stats.connections;
    log->info("sim-peer: connected to {}:{}", host, port);
    rx.clear();
    TimestampNs next = monotonicNowNs() + stepNs;
    bool connected = true;
    while (connected && !expired()) {
      // Wait for events until the next step is due; apply every complete frame.
      for (;;) {
        const TimestampNs now = monotonicNowNs();
        const int waitMs = now >= next ? 0 : static_cast<int>((next - now) / 1'000'000);
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, waitMs) <= 0) break;
        std::uint8_t buf[4096];
        const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
        if (n <= 0) {
          if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
          connected = false;
          break;
        }
        rx.insert(rx.end(), buf, buf + n);
        bool gotFrame = false;
        if (auto s = applyEvents(gotFrame); !s) {
          ::close(fd);
          return std::unexpected(s.error());
        }
        if (json && rx.size() > kMaxJsonLine) rx.clear();  // an endless line: drop it
        if (gotFrame && options.echo && !sendState(fd)) connected = false;
        if (monotonicNowNs() >= next) break;
      }
      if (!connected) break;
      sleepUntil(next);
      if (auto s = fmu.step(config.step); !s) {
        ::close(fd);
        return std::unexpected(s.error());
      }
      ++stats.steps;
      if (auto s = fmu.readOutputs(std::span<double>(state.data(), outputs.size())); !s) {
        ::close(fd);
        return std::unexpected(s.error());
      }
      if (!sendState(fd)) connected = false;
      next += stepNs;
      if (monotonicNowNs() - next > 10 * stepNs) next = monotonicNowNs() + stepNs;  // too late: drop real time
    }
    ::close(fd);
    if (!expired()) log->info("sim-peer: disconnected; reconnecting");
  }
  return stats;
}

}  // namespace imp::behavior
