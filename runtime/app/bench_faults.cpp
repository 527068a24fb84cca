#include "runtime/app/bench_faults.hpp"

#include <cstdio>
#include <functional>
#include <iostream>
#include <vector>

#include "runtime/app/command.hpp"
#include "runtime/app/fault_cases.hpp"
#include "runtime/core/json.hpp"

namespace imp::app {
namespace {

struct Case {
  const char* name;
  std::function<FaultRow()> run;
};

std::vector<Case> cases(const ParamNode& config, const std::string& configPath) {
  return {{"camera_unplug_replug", [&] { return cameraUnplugReplug(config); }},
          {"one_eye_lost", [&] { return oneEyeLost(config); }},
          {"marker_lost", [&] { return markerLost(config); }},
          {"switch_bounce", [&] { return switchBounce(config); }},
          {"tcp_peer_killed_restarted", [&] { return tcpPeerRestart(config); }},
          {"fmu_step_error", [&] { return fmuStepFault(config, "error"); }},
          {"fmu_step_discard", [&] { return fmuStepFault(config, "discard"); }},
          {"fmu_step_crash", [&] { return fmuStepFault(config, "crash"); }},
          {"corrupt_mjpeg_frame", [] { return corruptMjpegFrame(); }},
          {"full_disk_while_recording", [&] { return fullDiskWhileRecording(config); }},
          {"sigkill_during_recording", [&] { return sigkillDuringRecording(configPath); }}};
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

CLI::App* addBenchFaults(CLI::App& bench, BenchFaultsArgs& args) {
  CLI::App* f = bench.add_subcommand("faults", "The fault matrix: faults injected on the sim rig, recovery and events lost");
  f->add_option("--config", args.config, "Run config (the sim rig)")->capture_default_str();
  f->add_option("--only", args.only, "Only the faults whose name contains this");
  f->add_flag("--json", args.json, "Print the figures as JSON");
  return f;
}

int benchFaults(const BenchFaultsArgs& args) {
  auto config = loadConfig(args.config);
  if (!config) return reportError(config.error(), kExitUsage);
  std::vector<FaultRow> rows;
  std::string names;  // for the error when --only matches none
  for (const Case& c : cases(*config, args.config)) {
    names += (names.empty() ? "" : ", ") + std::string(c.name);
    if (!args.only.empty() && std::string(c.name).find(args.only) == std::string::npos) continue;
    std::fprintf(stderr, "imp bench faults: %s ...\n", c.name);
    rows.push_back(c.run());
  }
  if (rows.empty()) return reportError({ErrorCode::InvalidArgument, "--only " + args.only + ": no fault by that name (the faults: " + names + ")"}, kExitUsage);
  if (args.json) std::cout << faultsJson(rows) << "\n";
  else printTable(rows);
  for (const FaultRow& r : rows)
    if (r.ran && !r.recovered) return kExitFailure;
  return kExitOk;
}

}  // namespace imp::app
