#pragma once
// A frame loop built from a run config as `imp run` builds it (product, rig, stages,
// VHMR, GL context), for the frame loop's tests to run N frames of.
#include <gtest/gtest.h>

#include <optional>

#include "runtime/app/rig_builder.hpp"
#include "runtime/app/run_setup.hpp"

namespace imp::test {

struct LoopFixture {
  explicit LoopFixture(const ParamNode& config) {
    app::registerBackends(registry);
    auto product = app::loadProduct(config);
    EXPECT_TRUE(product) << product.error().message;
    if (!product) return;
    auto built = app::buildRig(config, *product, registry, ::testing::TempDir());
    EXPECT_TRUE(built) << built.error().message;
    if (!built) return;
    rig.emplace(std::move(*built));
    auto s = app::configureStages(config, *product, options);
    EXPECT_TRUE(s) << s.error().message;
    auto v = app::configureVhmr(config, *rig, options);
    EXPECT_TRUE(v) << v.error().message;
    app::prepareGpu(options, *rig);
  }
  Result<pipeline::RunStats> run(std::uint64_t frames) {
    options.limits.frames = frames;
    pipeline::FrameLoop loop(*rig, options);
    return loop.run();
  }
  DeviceRegistry registry;
  std::optional<pipeline::Rig> rig;
  pipeline::LoopOptions options;
};

}  // namespace imp::test
