#pragma once
// A frame loop built from a run config as `imp run` builds it (product, rig, stages,
// VHMR, GL context), for the frame loop's tests to run N frames of.
#include <gtest/gtest.h>

#include <optional>

#include "runtime/pipeline/run_config_stages.hpp"
#include "tests/sim_rig.hpp"

namespace imp::test {

struct LoopFixture {
  explicit LoopFixture(const ParamNode& config) {
    auto product = pipeline::loadProduct(config);
    EXPECT_TRUE(product) << product.error().message;
    if (!product) return;
    auto built = openSimRig(config, *product, ::testing::TempDir());
    EXPECT_TRUE(built) << built.error().message;
    if (!built) return;
    rig.emplace(std::move(*built));
    auto s = pipeline::configureStages(config, *product, options);
    EXPECT_TRUE(s) << s.error().message;
    auto v = pipeline::configureVhmr(config, *rig, options);
    EXPECT_TRUE(v) << v.error().message;
    pipeline::prepareGpu(options, *rig, headlessGpu);
  }
  Result<pipeline::RunStats> run(std::uint64_t frames) {
    options.limits.frames = frames;
    pipeline::FrameLoop loop(*rig, options);
    return loop.run();
  }
  std::optional<pipeline::Rig> rig;
  pipeline::LoopOptions options;
};

}  // namespace imp::test
