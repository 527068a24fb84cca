#include <gtest/gtest.h>

#include "hal/registry.hpp"

namespace imp {
namespace {

class FakeSwitch final : public Switch {
 public:
  explicit FakeSwitch(std::string name) : life_(std::move(name)) {}
  DeviceState state() const override { return life_.state(); }
  Status start() override { return life_.toRunning(); }
  Status stop() override { return life_.toStopped(); }
  std::string describe() const override { return "fake"; }
  SwitchInfo info() const override { return {}; }
  Result<std::size_t> poll(std::vector<SwitchEvent>&) override { return 0; }
  bool pressed() const override { return false; }

 private:
  Lifecycle life_;
};

ParamNode deviceNode(const std::string& backend) {
  ParamNode n = ParamNode::map("rig.yaml", 7, "devices.switch");
  n.add("backend", ParamNode::scalar(backend, "rig.yaml", 8, "devices.switch.backend"));
  return n;
}

TEST(Registry, CreatesTheNamedBackend) {
  DeviceRegistry registry;
  registry.add<Switch>("fake", [](const DeviceRequest& r) -> Result<std::unique_ptr<Switch>> {
    return std::make_unique<FakeSwitch>(r.name);
  });
  RigContext context;
  const ParamNode config, node = deviceNode("fake");
  auto device = registry.create<Switch>({"switch", node, context});
  ASSERT_TRUE(device);
  EXPECT_EQ((*device)->describe(), "fake");
  EXPECT_EQ(registry.backends<Switch>(), std::vector<std::string>{"fake"});
  EXPECT_TRUE(registry.backends<StereoCamera>().empty());
}

TEST(Registry, UnknownBackendNamesTheKeyAndTheKnownOnes) {
  DeviceRegistry registry;
  registry.add<Switch>("sim", [](const DeviceRequest& r) -> Result<std::unique_ptr<Switch>> {
    return std::make_unique<FakeSwitch>(r.name);
  });
  RigContext context;
  const ParamNode config, node = deviceNode("gpoid");
  auto device = registry.create<Switch>({"switch", node, context});
  ASSERT_FALSE(device);
  EXPECT_EQ(device.error().code, ErrorCode::NotFound);
  EXPECT_EQ(device.error().message,
            "rig.yaml:8: devices.switch.backend: unknown switch backend 'gpoid' (registered: sim)");
}

TEST(Registry, FactoryErrorsCarryTheDeviceName) {
  DeviceRegistry registry;
  registry.add<Switch>("broken", [](const DeviceRequest&) -> Result<std::unique_ptr<Switch>> {
    return fail(ErrorCode::Io, "no such device");
  });
  RigContext context;
  const ParamNode config, node = deviceNode("broken");
  auto device = registry.create<Switch>({"switch", node, context});
  ASSERT_FALSE(device);
  EXPECT_EQ(device.error().message, "switch (broken): no such device");
}

TEST(Registry, BareYamlNullMeansTheNullBackend) {
  DeviceRegistry registry;
  registry.add<Switch>("null", [](const DeviceRequest& r) -> Result<std::unique_ptr<Switch>> {
    return std::make_unique<FakeSwitch>(r.name);
  });
  RigContext context;
  ParamNode node = ParamNode::map("rig.yaml", 7, "devices.switch");
  node.add("backend", ParamNode::null("rig.yaml", 8, "devices.switch.backend"));
  const ParamNode config;
  EXPECT_TRUE(registry.create<Switch>({"switch", node, context}));
}

TEST(RigContext, SharesOneObjectPerKey) {
  RigContext context;
  int made = 0;
  auto make = [&]() -> Result<std::shared_ptr<int>> {
    ++made;
    return std::make_shared<int>(42);
  };
  auto a = context.shared<int>("k", make);
  auto b = context.shared<int>("k", make);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->get(), b->get());
  EXPECT_EQ(made, 1);
  EXPECT_FALSE((context.shared<double>("k", [] { return Result<std::shared_ptr<double>>(std::make_shared<double>(1)); })));
}

}  // namespace
}  // namespace imp
