#pragma once
// How the sim devices of one rig find their shared clock and their part of the
// scenario (the run config's `scenario:` map).
#include <memory>

#include "hal/registry.hpp"
#include "sim_devices/sim_clock.hpp"

namespace imp::sim {

// The rig's one SimClock; `scenario.pace` is "fast" (default) or "realtime".
inline Result<std::shared_ptr<SimClock>> sharedClock(const DeviceRequest& request) {
  return request.context.shared<SimClock>("sim.clock", [&]() -> Result<std::shared_ptr<SimClock>> {
    std::string pace = "fast";
    if (const ParamNode* scenario = request.config.find("scenario")) {
      auto p = scenario->getOr<std::string>("pace", "fast");
      if (!p) return std::unexpected(p.error());
      if (*p != "fast" && *p != "realtime")
        return scenario->at("pace").value()->error("expected 'fast' or 'realtime', got '" + *p + "'");
      pace = *p;
    }
    return std::make_shared<SimClock>(pace == "realtime");
  });
}

// The scenario's section for one device kind (e.g. "switch"), or an empty map.
inline const ParamNode& scenarioSection(const DeviceRequest& request, std::string_view key) {
  static const ParamNode empty = ParamNode::map("", 0, "");
  const ParamNode* scenario = request.config.find("scenario");
  if (scenario == nullptr) return empty;
  const ParamNode* section = scenario->find(key);
  return section != nullptr ? *section : empty;
}

}  // namespace imp::sim
