#include "runtime/faults/fault_matrix.hpp"

#include <cstdio>
#include <functional>
#include <iostream>
#include <vector>

#include "runtime/core/json.hpp"
#include "runtime/core/run_config.hpp"
#include "runtime/faults/fault_cases.hpp"

namespace imp::faults {
namespace {

struct Case {
  const char* name;
  std::function<FaultRow()> run;
};

std::vector<Case> cases(const FaultParts& parts, const ParamNode& config, const std::string& configPath) {
  return {{"camera_unplug_replug", [&] { return cameraUnplugReplug(parts, config); }},
          {"one_eye_lost", [&] { return oneEyeLost(parts, config); }},
          {"marker_lost", [&] { return markerLost(parts, config); }},
          {"switch_bounce", [&] { return switchBounce(parts, config); }},
          {"tcp_peer_killed_restarted", [&] { return tcpPeerRestart(parts, config); }},
          {"fmu_step_error", [&] { return fmuStepFault(parts, config, "error"); }},
          {"fmu_step_discard", [&] { return fmuStepFault(parts, config, "discard"); }},
          {"fmu_step_crash", [&] { return fmuStepFault(parts, config, "crash"); }},
          {"corrupt_mjpeg_frame", [&] { return corruptMjpegFrame(parts); }},
          {"full_disk_while_recording", [&] { return fullDiskWhileRecording(parts, config); }},
          {"sigkill_during_recording", [&] { return sigkillDuringRecording(parts, configPath); }}};
}

std::string faultsJson(const std::vector<FaultRow>& rows) {
  json::Json list = json::Json::array();
  int recovered = 0, ran = 0;
  for (const FaultRow& r : rows) {
    recovered += r.ran && r.recovered;
    ran += r.ran;
    list.push_back({{"name", r.name}, {"ran", r.ran}, {"recovered", r.recovered},
                    {"recovery_ms", json::fixed(r.recoveryMs, 1)}, {"recovery_clock", r.clock},
                    {"events_lost", r.eventsLost},
                    {"through", r.through}, {"detail", r.detail}});
  }
  return json::formatJson({{"faults", list}, {"ran", ran}, {"recovered", recovered}}, json::Layout::Block);
}

void printTable(const std::vector<FaultRow>& rows) {
  std::printf("imp bench faults: each fault injected on the simulated rig\n");
  std::printf("  %-27s %-10s %12s %-7s %12s\n", "fault", "recovered", "recovery ms", "(clock)", "events lost");
  for (const FaultRow& r : rows) {
    std::printf("  %-27s %-10s %12.1f %-7s %12llu\n", r.name.c_str(), !r.ran ? "not run" : r.recovered ? "yes" : "NO",
                r.recoveryMs, r.clock, static_cast<unsigned long long>(r.eventsLost));
    std::printf("      %s%s\n", r.detail.c_str(), r.through == "sim rig" ? "" : (" [through " + r.through + "]").c_str());
  }
}

}  // namespace

Result<bool> runFaultMatrix(const FaultMatrixOptions& args, const FaultParts& parts) {
  auto config = config::loadRunConfig(args.config);
  if (!config) return std::unexpected(config.error());
  std::vector<FaultRow> rows;
  std::string names;  // for the error when --only matches none
  for (const Case& c : cases(parts, *config, args.config)) {
    names += (names.empty() ? "" : ", ") + std::string(c.name);
    if (!args.only.empty() && std::string(c.name).find(args.only) == std::string::npos) continue;
    std::fprintf(stderr, "imp bench faults: %s ...\n", c.name);
    rows.push_back(c.run());
  }
  if (rows.empty())
    return fail(ErrorCode::InvalidArgument, "--only " + args.only + ": no fault by that name (the faults: " + names + ")");
  if (args.json) std::cout << faultsJson(rows) << "\n";
  else printTable(rows);
  for (const FaultRow& r : rows)
    if (r.ran && !r.recovered) return false;
  return true;
}

}  // namespace imp::faults
