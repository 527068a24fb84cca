#include "runtime/pipeline/run_stats.hpp"

#include "runtime/core/file_write.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "runtime/core/json.hpp"

namespace imp::pipeline {

Percentiles percentiles(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  return {quantileOfSorted(v, 0.50), quantileOfSorted(v, 0.99), v.back()};
}

Percentiles percentiles(const SampleSeries& s) {
  if (s.empty()) return {};
  return {s.quantile(0.50), s.quantile(0.99), s.max()};
}

namespace {

using json::Json;

// Four significant digits: a time or rate is read, not compared to the last bit.
Json number(double x) { return json::significant(x, 4); }

Json percentileJson(const SampleSeries& samples) {
  const Percentiles p = percentiles(samples);
  return {{"p50", number(p.p50)}, {"p99", number(p.p99)}, {"max", number(p.max)}};
}

Json trackingJson(const RunStats& s) {
  Json t = {{"stereo", s.trackingModes[0]}, {"mono_left", s.trackingModes[1]}, {"mono_right", s.trackingModes[2]},
            {"lost", s.trackingModes[3]}};
  if (!s.poseErrorMm.empty()) {
    t["trans_err_mm"] = percentileJson(s.poseErrorMm);
    t["rot_err_deg"] = percentileJson(s.poseErrorDeg);
  }
  return t;
}

// The deadline (issue 6) and what the loop gave up to keep it.
void addDeadlineJson(const RunStats& s, Json& j) {
  j["budget_ms"] = number(s.budgetMs);
  j["deadline_misses"] = s.deadlineMisses;
  j["frame_deadline_misses"] = s.frameDeadlineMisses;
  j["degraded"] = {{"roi_only", s.degraded.roiOnly}, {"pose_reused", s.degraded.poseReused},
                   {"hand_reused", s.degraded.handReused}, {"vhmr_off", s.degraded.vhmrOff}};
  j["cpu_frame_ms"] = percentileJson(s.cpuFrameMs);
  const Percentiles l = percentiles(s.latencyMs);
  j["latency_ms"] = {{"p50", number(l.p50)}, {"p99", number(l.p99)},
                     {"from", s.latencyFromCameraTimestamp ? "camera_timestamp" : "acquire"}};
}

}  // namespace

std::string RunStats::toJson() const {
  Json j = {{"frames", frames}, {"dropped", dropped}, {"camera_errors", cameraErrors},
            {"duration_s", number(durationS)}, {"fps", number(durationS > 0 ? frames / durationS : 0)},
            {"switch_events", switchEvents}, {"encoder_events", encoderEvents}, {"tags_detected", tagsDetected},
            {"recorded_frames", recordedFrames}};
  if (!recordingError.empty()) j["recording_error"] = recordingError;
  j["tracking"] = trackingJson(*this);
  j["eye_missing"] = {{"left", eyeMissing[0]}, {"right", eyeMissing[1]}};
  j["fingertips_found"] = fingertipsFound;
  j["interaction_events"] = interactionEvents;
  j["presses_without_control"] = pressesWithoutControl;
  j["hand_errors"] = handErrors;
  j["vhmr_frames"] = vhmrFrames;
  j["vhmr_hand_frames"] = vhmrHandFrames;
  j["behavior_events_sent"] = behaviorEventsSent;
  j["behavior_events_refused"] = behaviorEventsRefused;
  if (!behavior.kind.empty()) {
    j["behavior"] = {{"kind", behavior.kind}, {"state", behavior.state}, {"steps", behavior.steps}};
    if (!behavior.reason.empty()) j["behavior"]["reason"] = behavior.reason;
    if (behavior.kind == "tcp") {
      j["behavior"]["connections"] = behavior.connections;
      // A model that talks: one state frame shown at least. A client that connected and
      // sent a byte is not the model (issue 30: strays made this true).
      j["behavior"]["model_connected"] = behavior.steps > 0;
      j["behavior"]["frames_rejected"] = behavior.framesRejected;
      j["behavior"]["frames_implausible"] = behavior.framesImplausible;
    }
  }
  j["renderer"] = renderer;
  addDeadlineJson(*this, j);
  j["frame_ms"] = percentileJson(frameMs);
  Json stages = Json::object();
  for (const auto& [stage, samples] : stageMs) stages[stage] = percentileJson(samples);
  j["stage_ms"] = std::move(stages);
  if (haptics) {
    j["haptics"] = haptics::toJson(*haptics);
    j["haptics"]["frames_with_tool"] = hapticFramesShown;
  }
  return json::formatJson(j, json::Layout::Block) + "\n";
}

std::string RunStats::summaryLine() const {
  const Percentiles f = percentiles(frameMs);
  char buf[384];
  std::snprintf(buf, sizeof buf,
                "%llu frames in %.2f s (%.1f fps), %llu dropped, %llu camera errors, frame p50 %.1f ms "
                "p99 %.1f ms, cpu p99 %.2f ms, %llu deadline misses (%.1f ms), %llu switch + %llu knob events",
                static_cast<unsigned long long>(frames), durationS, durationS > 0 ? frames / durationS : 0.0,
                static_cast<unsigned long long>(dropped), static_cast<unsigned long long>(cameraErrors), f.p50,
                f.p99, percentiles(cpuFrameMs).p99, static_cast<unsigned long long>(deadlineMisses), budgetMs,
                static_cast<unsigned long long>(switchEvents), static_cast<unsigned long long>(encoderEvents));
  return buf;
}

Status writeTextFile(const std::string& path, const std::string& text) { return files::writeAtomically(path, text); }

}  // namespace imp::pipeline
