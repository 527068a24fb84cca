#pragma once
// Behavior over TCP for a live model (dissertation 4.2.1's SimLib link, today Simulink's own
// TCP/IP Send/Receive blocks, so no custom S-function). The runtime is the server; one thread
// multiplexes the listening socket and the clients with poll(), so the frame loop never waits.
//
// Events are applied to a vector of element values (press counters add, `set` events replace)
// and the whole vector goes out as one frame per batch, and again to every client that connects:
// after a reconnect the peer sees every press made meanwhile (cumulative counters), none lost.
#include <atomic>
#include <deque>
#include <memory>
#include <thread>

#include "runtime/behavior/behavior_base.hpp"
#include "runtime/core/behavior_config.hpp"

namespace imp::behavior {

class TcpBehavior final : public BehaviorBase {
 public:
  static Result<std::unique_ptr<TcpBehavior>> create(const BehaviorConfig& config);
  ~TcpBehavior() override;

  // Binds and listens (an error names the config key and the address), then starts the thread.
  Status start() override;
  void stop() override;
  int port() const { return boundPort_; }  // the port actually bound (config port 0 = any)
  // Drops every connection now, as a network failure would (tests and `imp bench behavior`).
  void forceDisconnect();

  BehaviorStats stats() const override;

  // Simulink's Send and Receive blocks are two clients; room for strays, and when it is
  // full the oldest client that never sent a whole frame makes room - one stuck mid-frame
  // first, then one that never sent a byte (idle connections must not lock the model out).
  static constexpr std::size_t kMaxClients = 16;
  // A client holding part of a frame this long is dropped: a model sends a frame at once
  // (issue 30: 16 clients that each sent one byte locked the model out for the whole run).
  static constexpr TimestampNs kPartialFrameTimeoutNs = 2'000'000'000;
  // State frames from one client that cannot be what the model means, in a row, before
  // that client is dropped: random bytes are not product state.
  static constexpr int kMaxImplausibleInARow = 3;

 private:
  struct Client {
    int fd = -1;
    std::vector<std::uint8_t> rx, tx;
    TimestampNs acceptedNs = 0;
    std::uint64_t bytesIn = 0;
    int implausibleInARow = 0;
    std::uint64_t framesIn = 0;       // state frames shown
    TimestampNs partialSinceNs = 0;   // since when rx holds part of a frame (0: none)
  };
  TcpBehavior() = default;
  void run();
  void acceptClient();
  void readClient(Client& c);
  bool consumeRaw(Client& c);   // false: the connection was closed
  bool consumeJson(Client& c);
  void publish(Client& c, double seq);
  // The state frame just decoded, against what the prototype declares (warned once).
  bool checkPlausible(Client& c);  // false: do not publish this frame
  bool makeRoom();                 // closes the oldest client that sent no frame; false when there is none
  void dropStalledClients();       // those holding part of a frame past kPartialFrameTimeoutNs
  // Reads of a size no whole number of frames makes suggest another element count.
  void checkBurst(std::size_t bytes);
  void closeClient(Client& c, const std::string& why);
  void flushEvents(bool force);
  void queueFrame(Client& c);
  void writeClient(Client& c);
  void onQueued() override { wake(); }
  void wake();
  std::string address() const;

  BehaviorConfig config_;
  std::vector<bool> addMode_;
  std::vector<std::optional<DetentCounter>> detents_;  // mode detents: angles -> detents, added
  std::vector<double> eventValues_;  // element values of the events frame
  std::vector<std::uint8_t> frame_;
  std::vector<double> decoded_;  // raw: the last frame; jsonl: the state values so far (+ seq)
  std::vector<double> lastGood_;  // decoded_ as of the last plausible frame
  std::deque<Event> pending_;  // link thread only
  std::vector<Client> clients_;
  int listenFd_ = -1, wakeFd_ = -1, boundPort_ = 0;
  std::thread thread_;
  std::atomic<bool> stopRequested_{false}, dropRequested_{false};
  std::uint64_t lastSeq_ = 0;
  std::atomic<std::uint64_t> frames_{0}, rejected_{0}, implausible_{0}, connections_{0};
  bool warnedImplausible_ = false;  // link thread only
  std::atomic<bool> warnedCount_{false};
  int oddBursts_ = 0;
  std::atomic<std::size_t> oddBurstElements_{0};  // the fewest elements an odd burst held
};

}  // namespace imp::behavior
