// The rows of `imp bench faults` fail when their fault did not take effect (issue 29): run on
// the sim rig as `imp run` prepares it, once as the row asks and once with the fault taken
// back out of the config on its way to the rig - a row that passed both would not be
// measuring its fault.
#include <gtest/gtest.h>

#include <functional>

#include "runtime/core/run_config.hpp"
#include "runtime/faults/fault_cases.hpp"
#include "runtime/faults/fault_loop.hpp"
#include "runtime/pipeline/run_config_stages.hpp"
#include "test_config.hpp"
#include "tests/sim_rig.hpp"

namespace imp::faults {
namespace {

// The frame loop on the sim rig from `config`, after `tamper` edited it.
FaultParts simParts(std::function<void(ParamNode&)> tamper = {}) {
  FaultParts parts;
  parts.withRun = [tamper](const ParamNode& given, const std::string& out, const FaultParts::RunBody& body) -> Status {
    ParamNode config = given;
    if (tamper) tamper(config);
    auto product = pipeline::loadProduct(config);
    if (!product) return std::unexpected(product.error());
    auto rig = test::openSimRig(config, *product, out);
    if (!rig) return std::unexpected(rig.error());
    pipeline::LoopOptions options;
    if (auto s = pipeline::configureStages(config, *product, options); !s) return s;
    Status s = body(*rig, options);
    return s;
  };
  return parts;
}

ParamNode hotMixer() {
  auto config = config::loadRunConfig(test::configPath("sim/hot-mixer.yaml"));
  EXPECT_TRUE(config) << config.error().message;
  return config ? *config : ParamNode{};
}

TEST(FaultRows, CameraUnplugRecoversOnlyFromAnUnplugThatHappened) {
  const ParamNode config = hotMixer();
  const FaultRow faulted = cameraUnplugReplug(simParts(), config);
  EXPECT_TRUE(faulted.recovered) << faulted.detail;
  EXPECT_EQ(faulted.detail.find(" 0 failed acquires"), std::string::npos) << faulted.detail;
  const FaultRow unfaulted = cameraUnplugReplug(simParts([](ParamNode& c) {
    ASSERT_TRUE(setYaml(c, {"rig", "devices", "camera", "faults"}, "{}"));
  }), config);
  EXPECT_FALSE(unfaulted.recovered) << "tracked throughout, with no acquire failed: " << unfaulted.detail;
  EXPECT_NE(unfaulted.detail.find(" 0 failed acquires"), std::string::npos) << unfaulted.detail;
}

TEST(FaultRows, SwitchBounceRecoversOnlyWhenTheContactBounced) {
  const ParamNode config = hotMixer();
  const FaultRow faulted = switchBounce(simParts(), config);
  EXPECT_TRUE(faulted.recovered) << faulted.detail;
  const FaultRow unfaulted = switchBounce(simParts([](ParamNode& c) {
    ASSERT_TRUE(setYaml(c, {"rig", "devices", "switch", "faults"}, "{}"));
  }), config);
  EXPECT_FALSE(unfaulted.recovered) << "the same edges with no bounce to filter: " << unfaulted.detail;
  EXPECT_NE(unfaulted.detail.find(", 0 raw edges taken for bounce"), std::string::npos) << unfaulted.detail;
}

}  // namespace
}  // namespace imp::faults
