#pragma once
// Shared by the integration tests: the source tree's config, loaded as the CLI does.
#include <gtest/gtest.h>

#include <string>

#include "runtime/config/yaml_loader.hpp"

namespace imp::test {

inline std::string configPath(const std::string& relative) { return std::string(IMP_TEST_CONFIG_DIR) + "/" + relative; }

inline ParamNode loadDefaultConfig() {
  auto config = config::loadYaml(configPath("sim/hot-mixer.yaml"));
  EXPECT_TRUE(config) << (config ? "" : config.error().message);
  return config ? *config : ParamNode{};
}

// A copy of `config` with `text` (YAML) replacing the top-level key `key`.
inline ParamNode withSection(const ParamNode& config, const std::string& key, const std::string& text) {
  ParamNode out = ParamNode::map(config.file(), 1, "");
  auto replacement = config::parseYaml(text, "test:" + key);
  EXPECT_TRUE(replacement) << (replacement ? "" : replacement.error().message);
  for (const auto& [k, v] : config.members()) out.add(k, k == key ? *replacement : v);
  return out;
}

}  // namespace imp::test
