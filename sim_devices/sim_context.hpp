#pragma once
// How the sim devices of one rig find their shared clock, their part of the scenario
// and the product on the desk: all through the RigContext, which the composition root
// fills from the run config (`scenario:` under kScenarioKey, the ProductModel under
// product::kRigContextKey) before any device opens.
#include <memory>

#include "hal/registry.hpp"
#include "runtime/core/product/product_model.hpp"
#include "sim_devices/sim_clock.hpp"

namespace imp::sim {

inline constexpr const char* kScenarioKey = "scenario";

// For the composition root (and tests): makes `scenario` (a run config's `scenario:`
// map) what the rig's sim devices read.
inline void provideScenario(RigContext& context, const ParamNode& scenario) {
  context.provide<ParamNode>(kScenarioKey, std::make_shared<const ParamNode>(scenario));
}

// The run config's `scenario:` map, or an empty map when it has none.
inline const ParamNode& scenario(const DeviceRequest& request) {
  static const ParamNode empty = ParamNode::map("", 0, "scenario");
  const ParamNode* node = request.context.find<ParamNode>(kScenarioKey);
  return node != nullptr ? *node : empty;
}

// The rig's one SimClock; `scenario.pace` is "fast" (default) or "realtime".
inline Result<std::shared_ptr<SimClock>> sharedClock(const DeviceRequest& request) {
  return request.context.shared<SimClock>("sim.clock", [&]() -> Result<std::shared_ptr<SimClock>> {
    const ParamNode& s = scenario(request);
    auto pace = s.getOr<std::string>("pace", "fast");
    if (!pace) return std::unexpected(pace.error());
    if (*pace != "fast" && *pace != "realtime")
      return s.at("pace").value()->error("expected 'fast' or 'realtime', got '" + *pace + "'");
    return std::make_shared<SimClock>(*pace == "realtime");
  });
}

// The scenario's section for one device kind (e.g. "switch"), or an empty map.
inline const ParamNode& scenarioSection(const DeviceRequest& request, std::string_view key) {
  static const ParamNode empty = ParamNode::map("", 0, "");
  const ParamNode* section = scenario(request).find(key);
  return section != nullptr ? *section : empty;
}

// The factory every scripted sim device shares: the rig's one clock, and the device's
// params with its scenario section (`scenarioKey`) parsed by `parse` into its config.
template <class Base, class Device, class Parse>
Result<std::unique_ptr<Base>> makeScriptedDevice(const DeviceRequest& request, std::string_view scenarioKey,
                                                  Parse parse) {
  auto clock = sharedClock(request);
  if (!clock) return std::unexpected(clock.error());
  auto config = parse(request.params, scenarioSection(request, scenarioKey));
  if (!config) return std::unexpected(config.error());
  return std::make_unique<Device>(request.name, std::move(*config), std::move(*clock));
}

// The product model the composition root provided; an empty one (no board, no
// prototype) when it provided none.
inline const product::ProductModel& productModel(const DeviceRequest& request) {
  static const product::ProductModel none;
  const auto* model = request.context.find<product::ProductModel>(product::kRigContextKey);
  return model != nullptr ? *model : none;
}

}  // namespace imp::sim
