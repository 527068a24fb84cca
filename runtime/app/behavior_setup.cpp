#include "runtime/app/behavior_setup.hpp"

#include "runtime/behavior/create_behavior.hpp"
#include "runtime/config/yaml_loader.hpp"

namespace imp::app {

Result<behavior::BehaviorConfig> loadPrototypeBehavior(const std::string& configPath) {
  auto cfg = config::loadYaml(configPath);
  if (!cfg) return std::unexpected(cfg.error());
  auto section = cfg->atPath({"prototype", "behavior"});
  if (!section) return std::unexpected(section.error());
  return behavior::parseBehaviorConfig(**section);
}

Result<std::unique_ptr<behavior::Behavior>> startPrototypeBehavior(const ParamNode& config) {
  const ParamNode* prototype = config.find("prototype");
  const ParamNode* section = prototype != nullptr ? prototype->find("behavior") : nullptr;
  if (section == nullptr) return std::unique_ptr<behavior::Behavior>();
  auto bc = behavior::parseBehaviorConfig(*section);
  if (!bc) return std::unexpected(bc.error());
  auto b = behavior::createBehavior(*bc);
  if (!b) return std::unexpected(b.error());
  if (auto s = (*b)->start(); !s) return std::unexpected(s.error());
  return std::move(*b);
}

std::string behaviorSummary(const behavior::Behavior& b) {
  const auto h = b.health();
  const auto st = b.stats();
  std::string line = std::string("behaviour: ") + behavior::toString(h.state);
  if (!h.reason.empty()) line += " (" + h.reason + ")";
  line += ", " + std::to_string(st.steps) + " steps, " + std::to_string(st.eventsSent) + " events sent, " +
          std::to_string(st.eventsLost) + " lost";
  return line;
}

}  // namespace imp::app
