#include "runtime/app/behavior_setup.hpp"

#include "runtime/config/yaml_loader.hpp"

namespace imp::app {

Result<behavior::BehaviorConfig> loadPrototypeBehavior(const std::string& configPath) {
  auto cfg = config::loadYaml(configPath);
  if (!cfg) return std::unexpected(cfg.error());
  auto section = cfg->atPath({"prototype", "behavior"});
  if (!section) return std::unexpected(section.error());
  return behavior::parseBehaviorConfig(**section);
}

}  // namespace imp::app
