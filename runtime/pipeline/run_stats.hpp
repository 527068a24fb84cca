#pragma once
// What a run measured: counts and per-stage times, written as out/stats.json.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hal/result.hpp"
#include "runtime/core/sample_series.hpp"
#include "runtime/haptics/haptic_stats.hpp"
#include "runtime/pipeline/degrade_policy.hpp"

namespace imp::pipeline {

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
};
Percentiles percentiles(std::vector<double> samples);
Percentiles percentiles(const SampleSeries& samples);

struct RunStats {
  std::uint64_t frames = 0;
  std::uint64_t dropped = 0;
  std::uint64_t cameraErrors = 0;  // acquire() failures (disconnects, timeouts)
  double durationS = 0;
  std::uint64_t switchEvents = 0;
  std::uint64_t encoderEvents = 0;
  std::uint64_t tagsDetected = 0;     // summed over frames and eyes
  std::uint64_t recordedFrames = 0;
  std::string recordingError;  // why the recording stopped early (the run went on); empty: it did not
  std::uint64_t trackingModes[4] = {0, 0, 0, 0};  // stereo, mono-left, mono-right, lost
  std::uint64_t eyeMissing[2] = {0, 0};  // frames without the left / right image (that camera gone)
  SampleSeries poseErrorMm, poseErrorDeg;   // against ground truth, where frames carry it
  std::uint64_t fingertipsFound = 0;        // summed over frames and eyes
  std::uint64_t interactionEvents = 0;      // button/knob events sent towards the behaviour model
  std::uint64_t pressesWithoutControl = 0;  // glove presses that pointed at no button
  std::uint64_t handErrors = 0;  // frames the hand stage could not process (e.g. a YUYV camera)
  std::uint64_t vhmrFrames = 0;  // frames composited with the device erased (issue 14; off: degraded.vhmr_off)
  std::uint64_t vhmrHandFrames = 0;  // of those, frames whose mask H had the hand in an eye
  std::uint64_t behaviorEventsSent = 0, behaviorEventsRefused = 0;
  // The behaviour model as the run ended (empty kind: none). For a TCP link, `connections`
  // 0 means no model ever connected: the run is not silent about it.
  struct BehaviorReport {
    std::string kind, state, reason;
    std::uint64_t steps = 0, connections = 0, framesRejected = 0, framesImplausible = 0;
  } behavior;
  // Fixed memory whatever the run's length (SampleSeries): a daemon runs for days.
  std::map<std::string, SampleSeries> stageMs;
  SampleSeries frameMs;
  // The deadline (issue 6): CPU stages (input, detect, track, hand, state, overlay) per
  // frame against budgetMs; the whole frame (with rendering and present) separately.
  double budgetMs = 0;
  SampleSeries cpuFrameMs;
  std::uint64_t deadlineMisses = 0;       // CPU stages over budget
  std::uint64_t frameDeadlineMisses = 0;  // whole frame over budget (rendering included)
  DegradeCounts degraded;
  // Camera timestamp -> frame presented; from the acquire instead where the camera's
  // clock is not the monotonic one of this process (the fast-paced sim).
  SampleSeries latencyMs;
  bool latencyFromCameraTimestamp = true;
  std::string renderer;  // the GL renderer, or "cpu overlay"
  std::optional<haptics::HapticStats> haptics;  // when a haptic loop ran beside the frames
  std::uint64_t hapticFramesShown = 0;           // frames that drew the virtual tool

  std::string toJson() const;
  std::string summaryLine() const;
};

Status writeTextFile(const std::string& path, const std::string& text);

}  // namespace imp::pipeline
