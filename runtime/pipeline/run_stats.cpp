#include "runtime/pipeline/run_stats.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>

namespace imp::pipeline {

Percentiles percentiles(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))]; };
  return {at(0.50), at(0.99), v.back()};
}

namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

std::string percentileJson(const std::vector<double>& samples) {
  const Percentiles p = percentiles(samples);
  return "{\"p50\": " + number(p.p50) + ", \"p99\": " + number(p.p99) + ", \"max\": " + number(p.max) + "}";
}

}  // namespace

std::string RunStats::toJson() const {
  std::string j = "{\n";
  j += "  \"frames\": " + std::to_string(frames) + ",\n";
  j += "  \"dropped\": " + std::to_string(dropped) + ",\n";
  j += "  \"camera_errors\": " + std::to_string(cameraErrors) + ",\n";
  j += "  \"duration_s\": " + number(durationS) + ",\n";
  j += "  \"fps\": " + number(durationS > 0 ? frames / durationS : 0) + ",\n";
  j += "  \"switch_events\": " + std::to_string(switchEvents) + ",\n";
  j += "  \"encoder_events\": " + std::to_string(encoderEvents) + ",\n";
  j += "  \"tags_detected\": " + std::to_string(tagsDetected) + ",\n";
  j += "  \"recorded_frames\": " + std::to_string(recordedFrames) + ",\n";
  j += "  \"tracking\": {\"stereo\": " + std::to_string(trackingModes[0]) +
       ", \"mono_left\": " + std::to_string(trackingModes[1]) + ", \"mono_right\": " + std::to_string(trackingModes[2]) +
       ", \"lost\": " + std::to_string(trackingModes[3]);
  if (!poseErrorMm.empty())
    j += ", \"trans_err_mm\": " + percentileJson(poseErrorMm) + ", \"rot_err_deg\": " + percentileJson(poseErrorDeg);
  j += "},\n";
  j += "  \"eye_missing\": {\"left\": " + std::to_string(eyeMissing[0]) + ", \"right\": " + std::to_string(eyeMissing[1]) + "},\n";
  j += "  \"fingertips_found\": " + std::to_string(fingertipsFound) + ",\n";
  j += "  \"interaction_events\": " + std::to_string(interactionEvents) + ",\n";
  j += "  \"presses_without_control\": " + std::to_string(pressesWithoutControl) + ",\n";
  j += "  \"hand_errors\": " + std::to_string(handErrors) + ",\n";
  j += "  \"behavior_events_sent\": " + std::to_string(behaviorEventsSent) + ",\n";
  j += "  \"behavior_events_refused\": " + std::to_string(behaviorEventsRefused) + ",\n";
  j += "  \"renderer\": \"" + renderer + "\",\n";
  j += "  \"budget_ms\": " + number(budgetMs) + ",\n";
  j += "  \"deadline_misses\": " + std::to_string(deadlineMisses) + ",\n";
  j += "  \"frame_deadline_misses\": " + std::to_string(frameDeadlineMisses) + ",\n";
  j += "  \"degraded\": {\"roi_only\": " + std::to_string(degraded.roiOnly) + ", \"pose_reused\": " +
       std::to_string(degraded.poseReused) + ", \"hand_reused\": " + std::to_string(degraded.handReused) + "},\n";
  j += "  \"cpu_frame_ms\": " + percentileJson(cpuFrameMs) + ",\n";
  {
    const Percentiles l = percentiles(latencyMs);
    j += "  \"latency_ms\": {\"p50\": " + number(l.p50) + ", \"p99\": " + number(l.p99) + ", \"from\": \"" +
         (latencyFromCameraTimestamp ? "camera_timestamp" : "acquire") + "\"},\n";
  }
  j += "  \"frame_ms\": " + percentileJson(frameMs) + ",\n";
  j += "  \"stage_ms\": {";
  bool first = true;
  for (const auto& [stage, samples] : stageMs) {
    j += std::string(first ? "\n" : ",\n") + "    \"" + stage + "\": " + percentileJson(samples);
    first = false;
  }
  j += "\n  }\n}\n";
  return j;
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

Status writeTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return fail(ErrorCode::Io, path + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) return fail(ErrorCode::Io, path + ": write failed");
  return {};
}

}  // namespace imp::pipeline
