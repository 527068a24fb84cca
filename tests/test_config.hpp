#pragma once
// Shared by the integration tests: the source tree's config, loaded as the CLI does.
#include <gtest/gtest.h>

#include <string>

#include "hal/registry.hpp"
#include "runtime/core/product/product_model.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "sim_devices/sim_context.hpp"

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

// `context` given what the composition root gives a rig built from `config`: its
// product model and its scenario (for the sim devices). Returns `context`.
inline RigContext& withRunConfig(RigContext& context, const ParamNode& config) {
  auto product = product::ProductModel::parse(config);
  EXPECT_TRUE(product) << (product ? "" : product.error().message);
  if (product) context.provide<product::ProductModel>(product::kRigContextKey,
                                                      std::make_shared<const product::ProductModel>(*product));
  if (const ParamNode* scenario = config.find("scenario")) sim::provideScenario(context, *scenario);
  return context;
}

}  // namespace imp::test
