#pragma once
// The rows of `imp bench faults` (issue 17): each injects one fault on the simulated rig -
// through the sim devices' own fault keys, the behaviour's `inject_fault`, a killed
// process or a full file system - and says whether the station recovered, how long that
// took and whether any user event was lost. What a row could only reach through a seam
// (no V4L2 camera here) it says in `through`.
#include <cstdint>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"
#include "runtime/faults/fault_parts.hpp"

namespace imp::faults {

struct FaultRow {
  std::string name;
  bool recovered = false;
  double recoveryMs = 0;            // from the fault's end (or its start, where it does not end) to normal work
  const char* clock = "camera";     // which clock recoveryMs is on: the (simulated) camera's, or wall time
  std::uint64_t eventsLost = 0;     // user events that reached neither the model nor a counted refusal
  std::string detail;               // what was seen, in words
  std::string through = "sim rig";  // where it was injected
  bool ran = true;                  // false: this machine cannot inject it (detail says why)
};

// Frame loop faults on the sim rig (`config` is the run config; each case edits a copy).
FaultRow cameraUnplugReplug(const FaultParts& parts, const ParamNode& config);
FaultRow oneEyeLost(const FaultParts& parts, const ParamNode& config);
FaultRow markerLost(const FaultParts& parts, const ParamNode& config);
FaultRow switchBounce(const FaultParts& parts, const ParamNode& config);
FaultRow tcpPeerRestart(const FaultParts& parts, const ParamNode& config);
FaultRow fmuStepFault(const FaultParts& parts, const ParamNode& config, const std::string& kind);  // error, discard, crash

// Faults around the disk and the process.
FaultRow fullDiskWhileRecording(const FaultParts& parts, const ParamNode& config);
FaultRow sigkillDuringRecording(const FaultParts& parts, const std::string& configPath);
FaultRow corruptMjpegFrame(const FaultParts& parts);

}  // namespace imp::faults
