#pragma once
// `imp bench console` (issue 28): what observers of the web console cost the frame loop and
// what they get. A phase runs a session on the daemon (a task running, a mark every
// markEveryS) with N observers, each pulling the live view (multipart JPEG) and the
// timeline's event stream, for phaseS seconds on a freshly reloaded pipeline; the figures of
// a phase without observers and one with them, from the same daemon in the same run, are
// compared. Targets: deadline misses and CPU p99 unchanged (+-0.3 ms), >= 10 fps of live
// view to every observer, every timeline line on every page <= 200 ms after it was written;
// and, over a long observed phase (an hour: --watch-seconds 3600), the daemon's RSS grows
// <= 1 MB after its warm-up.
#include <cstdint>
#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::bench {

struct ConsoleBenchOptions {
  std::string host = "127.0.0.1";
  int port = 0;
  std::string token;  // the operator's: the bench drives the session
  double phaseS = 20;
  double markEveryS = 0.5;
  int daemonPid = 0;      // whose resident memory is sampled (0: none)
  double rssWarmupS = 30;  // RSS growth counts from this far into a phase (buffers, caches filled)
};

// The daemon's resident memory over a phase (/proc/PID/status VmRSS, kB).
struct RssFigures {
  long afterWarmupKb = 0, endKb = 0, maxKb = 0;
  long growthKb() const { return endKb - afterWarmupKb; }
};

struct ObserverFigures {
  double liveFps = 0;
  std::uint64_t liveFrames = 0;
  std::uint64_t marksSeen = 0;
  double latencyP50Ms = 0, latencyP99Ms = 0, latencyMaxMs = 0;  // mark written -> event received
};

struct ConsolePhase {
  int observers = 0;
  double seconds = 0;
  std::uint64_t frames = 0, deadlineMisses = 0, frameDeadlineMisses = 0;
  double cpuP99Ms = 0, fps = 0;
  std::uint64_t marksPut = 0;
  std::vector<ObserverFigures> clients;
  RssFigures rss;
};

// One phase: reload, wait for the new pipeline, start the session `participant` and its
// first task, run the observers and the marks, read the daemon's status, stop the session.
Result<ConsolePhase> runConsolePhase(const ConsoleBenchOptions& options, int observers, const std::string& participant);

std::string consoleBenchJson(const ConsolePhase& none, const ConsolePhase& watched);
std::string consoleBenchTable(const ConsolePhase& none, const ConsolePhase& watched);

}  // namespace imp::bench
