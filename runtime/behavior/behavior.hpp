#pragma once
// The link between the MR side and the product's behaviour model (dissertation 4.2.1): the
// frame loop sends user events and reads the latest state, all variables of one model step
// together. Nothing here blocks the caller; the model runs on its own thread (FMU) or peer (TCP).
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hal/clock.hpp"
#include "hal/result.hpp"

namespace imp::behavior {

enum class HealthState { Stopped, Running, Disconnected, Failed };
const char* toString(HealthState state);

struct Health {
  HealthState state = HealthState::Stopped;
  std::string reason;  // why Failed or Disconnected; empty otherwise
};

// One user event: which mapped event (index into eventNames()), its value, when, in what order.
struct Event {
  int id = -1;
  double value = 1.0;
  TimestampNs timestampNs = 0;
  std::uint64_t seq = 0;
};

// All mapped state variables of one model step, in stateNames() order.
struct StateSnapshot {
  std::uint64_t step = 0;          // model steps done; 0 = no step yet
  double simTime = 0.0;            // model time at the end of that step [s] (TCP: receive time)
  TimestampNs publishedNs = 0;     // CLOCK_MONOTONIC when it was published
  std::uint64_t lastEventSeq = 0;  // the newest event applied before that step (0 = none)
  std::vector<double> values;
};

struct BehaviorStats {
  std::uint64_t eventsSent = 0, eventsDelivered = 0, eventsLost = 0;
  std::uint64_t steps = 0, stepsSkipped = 0;  // skipped: real time lost beyond the catch-up limit
  std::uint64_t framesRejected = 0;           // TCP: malformed frames (their connection was closed)
  std::uint64_t framesImplausible = 0;        // TCP: frames whose values cannot be what the model meant
  std::uint64_t connections = 0;              // TCP: simulator connections accepted (0: no model ever came)
  std::uint64_t suspectedElements = 0;        // TCP: the element count the model's reads suggest (0: none)
};

class Behavior {
 public:
  virtual ~Behavior() = default;

  virtual Status start() = 0;
  virtual void stop() = 0;

  const std::vector<std::string>& eventNames() const { return eventNames_; }
  const std::vector<std::string>& stateNames() const { return stateNames_; }
  std::optional<int> eventId(std::string_view name) const;
  std::optional<int> stateIndex(std::string_view name) const;

  // Queues an event; returns its sequence number. Never blocks; a full queue is an error.
  // One producer thread (the frame loop): the queue behind it is single-producer.
  virtual Result<std::uint64_t> send(int eventId, double value = 1.0, TimestampNs timestampNs = 0) = 0;
  Result<std::uint64_t> send(std::string_view eventName, double value = 1.0);

  // Copies the newest whole snapshot into `out` (allocation-free once `out` is sized); false
  // while there is none yet (FMU: before start(); TCP: before the first state frame).
  // Call from one reader thread (the frame loop).
  virtual bool latest(StateSnapshot& out) = 0;
  virtual Health health() const = 0;
  virtual BehaviorStats stats() const = 0;

 protected:
  std::vector<std::string> eventNames_, stateNames_;
};

}  // namespace imp::behavior
