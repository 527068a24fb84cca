// The fault matrix's rows that run the frame loop on the sim rig: the camera, the marker,
// the switch and the behaviour model, each faulted through its own config keys.
#include <cstdio>

#include "runtime/faults/fault_cases.hpp"
#include "runtime/faults/fault_loop.hpp"

namespace imp::faults {
namespace {

using tracking::TrackingMode;

std::string fmt(const char* format, double a, double b = 0, double c = 0) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

// A row whose run failed outright: not recovered, with the run's own error.
bool failedRun(FaultRow& row, const LoopOutcome& o) {
  if (o.error.empty()) return false;
  row.detail = "the run failed: " + o.error;
  return true;
}

// The row with its fault written into `config`; a fault that could not be written fails the row
// (`detail` says why), and the row must not run: unfaulted, the run would pass it.
FaultRow prepared(const char* name, ParamNode& config, const std::vector<std::string>& path, const std::string& yaml) {
  FaultRow row{.name = name};
  if (auto s = setYaml(config, path, yaml); !s) row.detail = "the fault was not set: " + s.error().message;
  return row;
}

std::uint64_t countFrames(const LoopOutcome& o, double fromS, double toS, TrackingMode mode) {
  std::uint64_t n = 0;
  for (const FrameSeen& f : o.frames) n += f.timeS >= fromS && f.timeS < toS && f.mode == mode;
  return n;
}

}  // namespace

FaultRow cameraUnplugReplug(const FaultParts& parts, const ParamNode& base) {
  constexpr double kUnplug = 2.0, kReplug = 2.5;
  ParamNode config = base;
  FaultRow row = prepared("camera_unplug_replug", config, {"rig", "devices", "camera", "faults"},
                          "{disconnect_at: 2.0, reconnect_at: 2.5}");
  if (!row.detail.empty()) return row;
  const LoopOutcome o = runFaultLoop(parts, config, {});
  if (failedRun(row, o)) return row;
  const double back = firstTrackedAfter(o, kReplug);
  // Recovered from an unplug that happened: acquires failed while it was out.
  row.recovered = o.stats.cameraErrors > 0 && back >= 0 && o.stats.frames == 200;
  row.recoveryMs = back >= 0 ? (back - kReplug) * 1e3 : 0;
  row.eventsLost = o.eventsLost();
  row.detail = fmt("unplugged at %.1f s, back at %.1f s: ", kUnplug, kReplug) + std::to_string(o.stats.cameraErrors) +
               " failed acquires, " + (back >= 0 ? fmt("tracked again at %.3f s", back) : "never tracked again") + "; " +
               std::to_string(o.stats.pressesWithoutControl) + " presses pointed at no control (reported, not sent)";
  return row;
}

FaultRow oneEyeLost(const FaultParts& parts, const ParamNode& base) {
  constexpr double kLost = 2.0;
  ParamNode config = base;
  FaultRow row = prepared("one_eye_lost", config, {"rig", "devices", "camera", "faults"},
                          "{disconnect_at: 2.0, drop_eye: right}");
  if (!row.detail.empty()) return row;
  const LoopOutcome o = runFaultLoop(parts, config, {});
  if (failedRun(row, o)) return row;
  const double end = o.frames.empty() ? 0 : o.frames.back().timeS + 1;
  const std::uint64_t mono = countFrames(o, kLost, end, TrackingMode::MonoLeft);
  const std::uint64_t lost = countFrames(o, kLost, end, TrackingMode::Lost);
  double firstMono = -1;
  for (const FrameSeen& f : o.frames)
    if (f.timeS >= kLost && f.mode == TrackingMode::MonoLeft && firstMono < 0) firstMono = f.timeS;
  row.recovered = mono > 0 && o.stats.frames == 200 && o.stats.eyeMissing[1] > 0;
  row.recoveryMs = firstMono >= 0 ? (firstMono - kLost) * 1e3 : 0;
  row.eventsLost = o.eventsLost();
  row.detail = "right eye gone at 2.0 s: " + std::to_string(mono) + " frames tracked mono-left after it, " +
               std::to_string(lost) + " lost, " + std::to_string(o.stats.eyeMissing[1]) + " frames without the right image";
  return row;
}

FaultRow markerLost(const FaultParts& parts, const ParamNode& base) {
  constexpr double kAway = 2.02, kBack = 2.62;
  ParamNode config = base;
  // The head turns away from the desk for 0.6 s (nothing of the board in view), then back.
  FaultRow row = prepared("marker_lost", config, {"scenario", "head", "keyframes"},
                          "[{t: 0.0, position: [0, -0.38, 0.5], look_at: [0, 0.05, 0.08]},"
                          " {t: 2.0, position: [0, -0.38, 0.5], look_at: [0, 0.05, 0.08]},"
                          " {t: 2.02, position: [0, -0.38, 0.5], look_at: [3.0, -0.38, 0.5]},"
                          " {t: 2.6, position: [0, -0.38, 0.5], look_at: [3.0, -0.38, 0.5]},"
                          " {t: 2.62, position: [0, -0.38, 0.5], look_at: [0, 0.05, 0.08]},"
                          " {t: 9.0, position: [0, -0.38, 0.5], look_at: [0, 0.05, 0.08]}]");
  if (!row.detail.empty()) return row;
  const LoopOutcome o = runFaultLoop(parts, config, {});
  if (failedRun(row, o)) return row;
  std::uint64_t lost = 0, held = 0;
  for (const FrameSeen& f : o.frames)
    if (f.timeS > kAway && f.timeS < kBack - 0.02 && f.mode == TrackingMode::Lost) ++lost, held += f.held;
  const double back = firstTrackedAfter(o, kBack);
  row.recovered = lost > 0 && held == lost && back >= 0;
  row.recoveryMs = back >= 0 ? (back - kBack) * 1e3 : 0;
  row.eventsLost = o.eventsLost();
  row.detail = std::to_string(lost) + " frames flagged lost while the head looked away, " + std::to_string(held) +
               " of them holding the last pose; " + (back >= 0 ? fmt("tracked again at %.3f s", back) : "never again");
  return row;
}

FaultRow switchBounce(const FaultParts& parts, const ParamNode& base) {
  ParamNode config = base;
  FaultRow row = prepared("switch_bounce", config, {"rig", "devices", "switch", "faults"},
                          "{bounce: {count: 4, interval_ms: 0.5}}");
  if (!row.detail.empty()) return row;  // 4 ms of bounce, inside the 5 ms debounce
  const ParamNode* presses = nullptr;
  if (auto p = config.atPath({"scenario", "switch", "presses"})) presses = *p;
  const std::uint64_t scripted = presses ? 2 * presses->size() : 0;  // the injection plan: a close and an open each
  const LoopOutcome o = runFaultLoop(parts, config, {});
  if (failedRun(row, o)) return row;
  // The bounce happened - the debounce took edges for bounce - and none of it reached the loop.
  const std::uint64_t ignored = o.switchEdgesIgnored.value_or(0);
  row.recovered = scripted > 0 && o.stats.switchEvents == scripted && ignored > 0;
  row.eventsLost = o.stats.switchEvents < scripted ? scripted - o.stats.switchEvents : 0;
  row.eventsLost += o.eventsLost();
  row.detail = std::to_string(scripted / 2) + " presses, each edge bouncing 8 times in 4 ms: " +
               std::to_string(o.stats.switchEvents) + " switch edges reached the loop (" + std::to_string(scripted) +
               " expected), " + (o.switchEdgesIgnored ? std::to_string(ignored) : std::string("an uncounted number of")) +
               " raw edges taken for bounce; the debounce is the only delay";
  row.clock = "none";
  return row;
}

}  // namespace imp::faults
