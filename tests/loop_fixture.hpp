#pragma once
// A frame loop built from a run config as `imp run` builds it (product, rig, stages,
// VHMR, GL context, the behaviour model when asked), for the frame loop's tests to run N
// frames of.
#include <gtest/gtest.h>

#include <optional>

#include "runtime/pipeline/run_config_stages.hpp"
#include "tests/sim_rig.hpp"

namespace imp::test {

struct LoopFixture {
  explicit LoopFixture(const ParamNode& config) {
    auto loaded = pipeline::loadProduct(config);
    EXPECT_TRUE(loaded) << loaded.error().message;
    if (!loaded) return;
    product = *loaded;
    auto built = openSimRig(config, product, ::testing::TempDir());
    EXPECT_TRUE(built) << built.error().message;
    if (!built) return;
    rig.emplace(std::move(*built));
    auto s = pipeline::configureStages(config, product, options);
    EXPECT_TRUE(s) << s.error().message;
    auto v = pipeline::configureVhmr(config, *rig, options);
    EXPECT_TRUE(v) << v.error().message;
    pipeline::prepareGpu(options, *rig, headlessGpu);
  }
  ~LoopFixture() {
    if (options.behavior) options.behavior->stop();
  }
  // The prototype's behaviour model, started as `imp run` starts it (stopped with the fixture).
  bool startModel() {
    auto model = product ? pipeline::startBehavior(*product) : Result<std::shared_ptr<behavior::Behavior>>(nullptr);
    EXPECT_TRUE(model && *model) << (model ? "the prototype has no behaviour" : model.error().message);
    if (!model || !*model) return false;
    options.behavior = *model;
    return true;
  }
  Result<pipeline::RunStats> run(std::uint64_t frames) {
    options.limits.frames = frames;
    pipeline::FrameLoop loop(*rig, options);
    return loop.run();
  }
  std::shared_ptr<const product::ProductModel> product;
  std::optional<pipeline::Rig> rig;
  pipeline::LoopOptions options;
};

}  // namespace imp::test
