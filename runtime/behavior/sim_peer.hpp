#pragma once
// The simulator side of the TCP link for tests and demos (`imp sim-peer`): plays what a live
// Simulink model with TCP/IP Send/Receive blocks does. It connects to the runtime, applies each
// events frame to its FMU's variables, steps the FMU in real time and sends one state frame per
// step; on a drop it reconnects and its model keeps its state.
#include <atomic>
#include <cstdint>
#include <functional>

#include "runtime/core/behavior_config.hpp"

namespace imp::behavior {

struct SimPeerOptions {
  std::string host;  // default: config tcp.bind
  int port = 0;      // default: config tcp.port
  double duration = 0.0;  // s of real time; 0 = until stop
  // Echo mode (benchmarks): answer each events frame at once with a state frame, as well as
  // stepping, so a round trip measures the link, not the step wait.
  bool echo = false;
  double reconnectDelay = 0.05;  // s between connection attempts
};

struct SimPeerStats {
  std::uint64_t steps = 0, eventFrames = 0, stateFrames = 0, connections = 0;
  // The sequence number of the last event the peer applied (0: none, or the wire carries none -
  // raw frames without `seq_element`): what it received, counted on its side of the socket.
  std::uint64_t lastEventSeq = 0;
};

// Runs until `stop`, `duration` or a fatal error (FMU failure, bad mapping).
Result<SimPeerStats> runSimPeer(const BehaviorConfig& config, const SimPeerOptions& options,
                                const std::atomic<bool>& stop);

}  // namespace imp::behavior
