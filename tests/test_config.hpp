#pragma once
// Shared by the integration tests: the source tree's config, loaded as the CLI does.
#include <gtest/gtest.h>

#include <string>

#include "runtime/config/yaml_loader.hpp"

namespace imp::test {

inline std::string configPath(const std::string& relative) { return std::string(IMP_TEST_CONFIG_DIR) + "/" + relative; }

// The default run in fast pace: tests step simulated time frame by frame, whatever
// the machine's speed (the default run itself is paced in real time).
inline ParamNode loadDefaultConfig() {
  auto config = config::loadYaml(configPath("sim/hot-mixer.yaml"));
  EXPECT_TRUE(config) << (config ? "" : config.error().message);
  if (!config) return ParamNode{};
  ParamNode scenario = *config->at("scenario").value();
  scenario.set("pace", ParamNode::scalar("fast", "test", 0, "scenario.pace"));
  config->set("scenario", scenario);
  return *config;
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
