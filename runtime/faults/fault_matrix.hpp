#pragma once
// `imp bench faults [--json] [--only NAME]`: issue 17's fault matrix - each fault injected on
// the simulated rig, and whether the station recovered, how fast, and what it lost.
#include <string>

#include "runtime/core/config_files.hpp"
#include "runtime/faults/fault_parts.hpp"

namespace imp::faults {

struct FaultMatrixOptions {
  std::string config = config::kDefaultConfig;
  std::string only;  // run only the rows whose name contains this
  bool json = false;
};

// The rows run and printed (table or JSON); true when every row that ran recovered.
Result<bool> runFaultMatrix(const FaultMatrixOptions& options, const FaultParts& parts);

}  // namespace imp::faults
