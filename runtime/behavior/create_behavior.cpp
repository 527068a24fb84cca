#include "runtime/behavior/create_behavior.hpp"

#include "runtime/behavior/fmu_behavior.hpp"
#include "runtime/behavior/tcp_behavior.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp::behavior {

Result<std::unique_ptr<Behavior>> createBehavior(const BehaviorConfig& config) {
  if (config.kind == "tcp") {
    auto b = TcpBehavior::create(config);
    if (!b) return std::unexpected(b.error());
    return std::unique_ptr<Behavior>(std::move(*b));
  }
  auto b = FmuBehavior::create(config);
  if (!b) return std::unexpected(b.error());
  return std::unique_ptr<Behavior>(std::move(*b));
}

Result<behavior::BehaviorConfig> loadPrototypeBehavior(const std::string& configPath) {
  auto config = config::loadYaml(configPath);
  if (!config) return std::unexpected(config.error());
  auto section = config->atPath({"prototype", "behavior"});
  if (!section) return std::unexpected(section.error());
  return behavior::parseBehaviorConfig(**section);
}

std::string behaviorSummary(const Behavior& b) {
  const auto h = b.health();
  const auto st = b.stats();
  std::string line = std::string("behaviour: ") + toString(h.state);
  if (!h.reason.empty()) line += " (" + h.reason + ")";
  line += ", " + std::to_string(st.steps) + " steps, " + std::to_string(st.eventsSent) + " events sent, " +
          std::to_string(st.eventsLost) + " lost";
  return line;
}

}  // namespace imp::behavior
