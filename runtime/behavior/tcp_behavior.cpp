#include "runtime/behavior/tcp_behavior.hpp"

#include "runtime/behavior/raw_codec.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

#include "runtime/behavior/json_lines.hpp"
#include "runtime/behavior/state_plausibility.hpp"
#include "runtime/behavior/wire_layout.hpp"
#include "runtime/core/log.hpp"

namespace imp::behavior {

namespace {

constexpr std::size_t kMaxTxBytes = 1 << 20;  // a peer that stops reading is dropped, not buffered forever

std::shared_ptr<spdlog::logger> linkLog() {
  static auto log = imp::log::get("behavior");
  return log;
}

}  // namespace

Result<std::unique_ptr<TcpBehavior>> TcpBehavior::create(const BehaviorConfig& config) {
  std::unique_ptr<TcpBehavior> b(new TcpBehavior());
  b->config_ = config;
  for (const auto& e : config.events) {
    b->eventNames_.push_back(e.event);
    b->addMode_.push_back(e.mode != EventMode::Set);  // without a model description, auto = add
    b->detents_.push_back(e.mode == EventMode::Detents ? std::optional<DetentCounter>(DetentCounter(e)) : std::nullopt);
  }
  for (const auto& s : config.states) b->stateNames_.push_back(s.state);
  if (b->stateNames_.empty())
    return fail(ErrorCode::InvalidArgument, config.where + ": a tcp behaviour needs `states` (the element order)");
  b->eventValues_.assign(b->eventNames_.size(), 0.0);
  const std::size_t outElems = b->eventNames_.size() + (config.tcp.seqElement ? 1 : 0);
  b->frame_.resize(config.tcp.raw.frameBytes(outElems));
  b->decoded_.assign(b->stateNames_.size() + (config.tcp.seqElement ? 1 : 0), std::nan(""));
  b->lastGood_ = b->decoded_;
  b->resetState(b->stateNames_.size());
  return b;
}

TcpBehavior::~TcpBehavior() { stop(); }

std::string TcpBehavior::address() const { return config_.tcp.bind + ":" + std::to_string(boundPort_); }

Status TcpBehavior::start() {
  if (thread_.joinable()) return fail(ErrorCode::InvalidState, "behaviour link already running");
  const auto& tcp = config_.tcp;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(tcp.port));
  if (inet_pton(AF_INET, tcp.bind.c_str(), &addr.sin_addr) != 1)
    return fail(ErrorCode::InvalidArgument, tcp.where + ".bind: '" + tcp.bind + "' is not an IPv4 address");
  listenFd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listenFd_ < 0) return fail(ErrorCode::Io, std::string("socket: ") + std::strerror(errno));
  const int one = 1;
  setsockopt(listenFd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(listenFd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(listenFd_, 4) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listenFd_);
    listenFd_ = -1;
    return fail(ErrorCode::Io, tcp.where + ": cannot listen on " + tcp.bind + ":" + std::to_string(tcp.port) + ": " + why);
  }
  socklen_t len = sizeof addr;
  getsockname(listenFd_, reinterpret_cast<sockaddr*>(&addr), &len);
  boundPort_ = ntohs(addr.sin_port);
  wakeFd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  stopRequested_ = false;
  setHealth(HealthState::Disconnected, "waiting for the simulator to connect to " + address());
  thread_ = std::thread([this] { run(); });
  return {};
}

void TcpBehavior::wake() {
  if (wakeFd_ < 0) return;
  const std::uint64_t one = 1;
  [[maybe_unused]] auto n = ::write(wakeFd_, &one, sizeof one);  // eventfd: never blocks
}

void TcpBehavior::forceDisconnect() {
  dropRequested_ = true;
  wake();
}

void TcpBehavior::stop() {
  if (thread_.joinable() && frames_.load() == 0)
    linkLog()->warn("behaviour link: no model {} on {} during the run (start the runtime first, then the model: "
                    "Simulink's TCP/IP blocks do not retry)",
                    connections_.load() == 0 ? "connected" : "sent a state frame", address());
  stopRequested_ = true;
  wake();
  if (thread_.joinable()) thread_.join();
  for (auto& c : clients_)
    if (c.fd >= 0) ::close(c.fd);
  clients_.clear();
  if (listenFd_ >= 0) ::close(listenFd_);
  if (wakeFd_ >= 0) ::close(wakeFd_);
  listenFd_ = wakeFd_ = -1;
  if (healthState_.load() != HealthState::Failed) setHealth(HealthState::Stopped, "");
}

BehaviorStats TcpBehavior::stats() const {
  BehaviorStats s{sent_.load(), delivered_.load(), lost_.load(), frames_.load(), 0};
  s.framesRejected = rejected_.load();
  s.framesImplausible = implausible_.load();
  s.connections = connections_.load();
  s.suspectedElements = warnedCount_ ? oddBurstElements_.load() : 0;
  return s;
}

void TcpBehavior::run() {
  std::vector<pollfd> fds;
  while (!stopRequested_.load()) {
    fds.clear();
    fds.push_back({wakeFd_, POLLIN, 0});
    fds.push_back({listenFd_, POLLIN, 0});
    for (const auto& c : clients_) fds.push_back({c.fd, static_cast<short>(POLLIN | (c.tx.empty() ? 0 : POLLOUT)), 0});
    if (::poll(fds.data(), fds.size(), 100) < 0 && errno != EINTR) {
      setHealth(HealthState::Failed, std::string("poll: ") + std::strerror(errno));
      return;
    }
    if (fds[0].revents & POLLIN) {
      std::uint64_t n = 0;
      [[maybe_unused]] auto r = ::read(wakeFd_, &n, sizeof n);
    }
    if (dropRequested_.exchange(false)) {
      for (auto& c : clients_) closeClient(c, "connection dropped on request");
      std::erase_if(clients_, [](const Client& c) { return c.fd < 0; });
      continue;  // the poll set named those sockets
    }
    Event e;
    while (queue_.tryPop(e)) {
      if (pending_.size() >= static_cast<std::size_t>(config_.tcp.queue)) {
        pending_.pop_front();  // bounded while disconnected: the oldest goes, counted and said
        lost_.fetch_add(1);
        linkLog()->warn("behaviour link: event queue over {} while disconnected; dropped the oldest event",
                        config_.tcp.queue);
      }
      pending_.push_back(e);
    }
    for (std::size_t k = 0; k < clients_.size(); ++k) {
      const short re = fds[2 + k].revents;
      if (re & (POLLIN | POLLHUP | POLLERR)) readClient(clients_[k]);
      if (clients_[k].fd >= 0 && (re & POLLOUT)) writeClient(clients_[k]);
    }
    dropStalledClients();
    std::erase_if(clients_, [](const Client& c) { return c.fd < 0; });
    if (fds[1].revents & POLLIN) acceptClient();
    flushEvents(false);
  }
}

void TcpBehavior::acceptClient() {
  const int fd = ::accept4(listenFd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (fd < 0) return;
  if (clients_.size() >= kMaxClients && !makeRoom()) {
    linkLog()->warn("behaviour link: refused a client on {}: {} already connected", address(), kMaxClients);
    ::close(fd);
    return;
  }
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // small frames: no Nagle delay
  clients_.push_back({fd, {}, {}, monotonicNowNs(), 0, 0, 0, 0});
  connections_.fetch_add(1);
  linkLog()->info("behaviour link: simulator connected on {}", address());
  setHealth(HealthState::Running, "");
  flushEvents(true);  // the newcomer gets the current event vector at once
}

void TcpBehavior::dropStalledClients() {
  const TimestampNs now = monotonicNowNs();
  for (Client& c : clients_)
    if (c.fd >= 0 && c.partialSinceNs != 0 && now - c.partialSinceNs > kPartialFrameTimeoutNs)
      closeClient(c, "it sent " + std::to_string(c.rx.size()) + " bytes of a frame and not the rest within " +
                         std::to_string(kPartialFrameTimeoutNs / 1'000'000'000) + " s");
}

bool TcpBehavior::makeRoom() {
  // Rank: stuck mid-frame (never a whole frame) first, then never a byte; the oldest of a rank.
  auto rank = [](const Client& c) { return c.framesIn > 0 ? 0 : c.bytesIn > 0 ? 2 : 1; };
  Client* oldest = nullptr;
  for (Client& c : clients_)
    if (c.fd >= 0 && rank(c) > 0 &&
        (oldest == nullptr || rank(c) > rank(*oldest) || (rank(c) == rank(*oldest) && c.acceptedNs < oldest->acceptedNs)))
      oldest = &c;
  if (oldest == nullptr) return false;
  closeClient(*oldest, oldest->bytesIn > 0 ? "a connection that sent no whole frame made room for a new one"
                                           : "an idle connection made room for a new one");
  std::erase_if(clients_, [](const Client& c) { return c.fd < 0; });
  return true;
}

void TcpBehavior::flushEvents(bool force) {
  if (clients_.empty() || (pending_.empty() && !force)) return;
  const std::uint64_t batch = pending_.size();
  for (const Event& e : pending_) {
    const auto id = static_cast<std::size_t>(e.id);
    const double value = detents_[id] ? detents_[id]->delta(e.value) : e.value;
    eventValues_[id] = addMode_[id] ? eventValues_[id] + value : value;
    lastSeq_ = e.seq;
  }
  pending_.clear();
  if (config_.tcp.format == WireFormat::JsonLines) {
    const std::string line = encodeJsonLine("events", lastSeq_, eventNames_, eventValues_);
    frame_.assign(line.begin(), line.end());
  } else {
    std::vector<double> elements(eventValues_);
    if (config_.tcp.seqElement) elements.push_back(static_cast<double>(lastSeq_));
    encodeFrame(config_.tcp.raw, elements, frame_.data());
  }
  for (auto& c : clients_) queueFrame(c);
  delivered_.fetch_add(batch);
}

void TcpBehavior::queueFrame(Client& c) {
  if (c.tx.size() + frame_.size() > kMaxTxBytes) {
    closeClient(c, "the simulator does not read its events");
    return;
  }
  c.tx.insert(c.tx.end(), frame_.begin(), frame_.end());
  writeClient(c);
}

void TcpBehavior::writeClient(Client& c) {
  while (!c.tx.empty()) {
    const ssize_t n = ::send(c.fd, c.tx.data(), c.tx.size(), MSG_NOSIGNAL);
    if (n > 0) {
      c.tx.erase(c.tx.begin(), c.tx.begin() + n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;
    closeClient(c, std::string("send failed: ") + std::strerror(errno));
    return;
  }
}

void TcpBehavior::readClient(Client& c) {
  const std::size_t frameBytes = config_.tcp.raw.frameBytes(decoded_.size());
  std::uint8_t buf[8192];
  bool peerClosed = false;
  for (;;) {
    const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
    if (n == 0) {
      peerClosed = true;
      break;
    }
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
      closeClient(c, std::string("recv failed: ") + std::strerror(errno));
      return;
    }
    c.rx.insert(c.rx.end(), buf, buf + n);
    c.bytesIn += static_cast<std::uint64_t>(n);
    checkBurst(static_cast<std::size_t>(n));
  }
  const bool open = config_.tcp.format == WireFormat::JsonLines ? consumeJson(c) : consumeRaw(c);
  if (!open) return;
  c.partialSinceNs = c.rx.empty() ? 0 : c.partialSinceNs != 0 ? c.partialSinceNs : monotonicNowNs();
  if (!peerClosed) return;
  if (c.rx.empty()) closeClient(c, "the simulator closed the connection");
  else if (config_.tcp.format == WireFormat::JsonLines)
    closeClient(c, "the simulator closed the connection mid-line (" + std::to_string(c.rx.size()) + " bytes)");
  else
    closeClient(c, "the simulator closed the connection mid-frame (" + std::to_string(c.rx.size()) + " of " +
                       std::to_string(frameBytes) + " bytes)");
}

bool TcpBehavior::consumeRaw(Client& c) {
  const std::size_t frameBytes = config_.tcp.raw.frameBytes(decoded_.size());
  std::size_t at = 0;
  for (; c.rx.size() - at >= frameBytes; at += frameBytes) {
    if (auto s = decodeFrame(config_.tcp.raw, c.rx.data() + at, decoded_); !s) {
      rejected_.fetch_add(1);
      closeClient(c, "malformed state frame " + std::to_string(frames_.load() + 1) + ": " + s.error().message +
                         " (check element type, byte order and count: the prototype expects " +
                         frameSummary(config_, wireLayout(config_).states) + ")");
      return false;
    }
    if (!checkPlausible(c)) {
      if (c.implausibleInARow < kMaxImplausibleInARow) continue;
      closeClient(c, std::to_string(kMaxImplausibleInARow) + " state frames in a row that cannot be the model's: it "
                     "does not send the prototype's layout (" + frameSummary(config_, wireLayout(config_).states) + ")");
      return false;
    }
    publish(c, config_.tcp.seqElement ? decoded_.back() : 0.0);
  }
  c.rx.erase(c.rx.begin(), c.rx.begin() + static_cast<std::ptrdiff_t>(at));
  return true;
}

bool TcpBehavior::consumeJson(Client& c) {
  std::size_t at = 0;
  for (;;) {
    const auto begin = c.rx.begin() + static_cast<std::ptrdiff_t>(at);
    const auto nl = std::find(begin, c.rx.end(), static_cast<std::uint8_t>('\n'));
    if (nl == c.rx.end()) break;
    const std::string_view line(reinterpret_cast<const char*>(&*begin), static_cast<std::size_t>(nl - begin));
    at += line.size() + 1;
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    auto frame = parseJsonLine(line, "state");
    if (!frame) {
      rejected_.fetch_add(1);
      closeClient(c, "malformed state line " + std::to_string(frames_.load() + 1) + ": " + frame.error().message);
      return false;
    }
    for (const auto& [name, value] : frame->values)
      if (auto k = stateIndex(name)) decoded_[static_cast<std::size_t>(*k)] = value;  // unknown names: ignored
    if (!checkPlausible(c)) continue;
    publish(c, frame->seq.value_or(0.0));
  }
  c.rx.erase(c.rx.begin(), c.rx.begin() + static_cast<std::ptrdiff_t>(at));
  if (c.rx.size() > kMaxJsonLine) {
    rejected_.fetch_add(1);
    closeClient(c, "oversized state line (over " + std::to_string(kMaxJsonLine) + " bytes without a newline)");
    return false;
  }
  return true;
}

void TcpBehavior::publish(Client& c, double seq) {
  ++c.framesIn;
  StateSnapshot& snap = state_.back();
  std::copy(decoded_.begin(), decoded_.begin() + static_cast<std::ptrdiff_t>(snap.values.size()), snap.values.begin());
  snap.step = frames_.fetch_add(1) + 1;
  snap.lastEventSeq = echoedSequence(seq);
  snap.publishedNs = monotonicNowNs();
  snap.simTime = nsToSeconds(snap.publishedNs);
  state_.publish();
}

bool TcpBehavior::checkPlausible(Client& c) {
  const std::span<const double> values(decoded_.data(), stateNames_.size());
  const ElementType type = config_.tcp.format == WireFormat::Raw ? config_.tcp.raw.type : ElementType::Double;
  const std::string why = implausibleState(values, config_.states, type);
  if (why.empty()) {
    c.implausibleInARow = 0;
    std::copy(decoded_.begin(), decoded_.end(), lastGood_.begin());
    return true;
  }
  std::copy(lastGood_.begin(), lastGood_.end(), decoded_.begin());  // a JSON line's bad values must not linger
  implausible_.fetch_add(1);
  ++c.implausibleInARow;
  if (std::exchange(warnedImplausible_, true)) return false;
  linkLog()->warn("behaviour link: state frame {} looks wrong: {}. Likely the byte order or the element count "
                  "differ between the model and the prototype, which expects {} (`imp behavior layout` prints "
                  "the table); such frames are not shown and counted (framesImplausible)",
                  frames_.load() + 1, why, frameSummary(config_, wireLayout(config_).states));
  return false;
}

void TcpBehavior::checkBurst(std::size_t bytes) {
  if (config_.tcp.format != WireFormat::Raw || warnedCount_) return;
  const std::size_t element = elementSize(config_.tcp.raw.type);
  const std::size_t frameBytes = config_.tcp.raw.frameBytes(decoded_.size());
  if (bytes % frameBytes == 0 || bytes % element != 0 || bytes >= 8192) return;  // whole frames, or a full buffer
  const std::size_t elements = bytes / element;
  oddBurstElements_ = oddBurstElements_ == 0 ? elements : std::min(oddBurstElements_.load(), elements);
  if (++oddBursts_ < 3) return;
  warnedCount_.store(true);
  linkLog()->warn("behaviour link: the model sends {} bytes at a time ({} elements), not whole frames of {}: it "
                  "probably sends {} elements per frame where the prototype expects {} (`imp behavior layout`)",
                  bytes, elements, frameSummary(config_, wireLayout(config_).states), oddBurstElements_.load(),
                  decoded_.size());
}

void TcpBehavior::closeClient(Client& c, const std::string& why) {
  if (c.fd < 0) return;
  linkLog()->warn("behaviour link {}: closing a connection: {}", address(), why);
  ::close(c.fd);
  c.fd = -1;
  c.rx.clear();
  c.tx.clear();
  bool any = false;
  for (const auto& other : clients_) any = any || other.fd >= 0;
  if (!any) setHealth(HealthState::Disconnected, why + "; waiting for the simulator on " + address());
}

}  // namespace imp::behavior
