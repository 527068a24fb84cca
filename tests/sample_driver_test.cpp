// drivers/sample, the backend to copy: presses written into a real FIFO arrive as
// debounced switch events through the registry, and bad config names its key.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "drivers/sample/register.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp::drivers::sample {
namespace {

struct Fifo {
  std::string path = ::testing::TempDir() + "/imp_sample_switch_" + std::to_string(::getpid());
  Fifo() {
    std::filesystem::remove(path);
    EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0);
  }
  ~Fifo() { std::filesystem::remove(path); }
};

Result<std::unique_ptr<Switch>> create(const std::string& yaml) {
  auto node = config::parseYaml(yaml, "rig.yaml");
  EXPECT_TRUE(node) << node.error().message;
  DeviceRegistry registry;
  registerBackends(registry);
  RigContext context;
  return registry.create<Switch>(DeviceRequest{"switch", *node, context});
}

TEST(SampleDriver, LinesInTheFifoArePresses) {
  Fifo fifo;
  auto sw = create("backend: sample\npath: " + fifo.path + "\ndebounce_ms: 0\n");
  ASSERT_TRUE(sw) << sw.error().message;
  EXPECT_NE((*sw)->describe().find(fifo.path), std::string::npos);
  ASSERT_TRUE((*sw)->start());
  std::vector<SwitchEvent> events;
  ASSERT_TRUE((*sw)->poll(events));  // no writer yet: nothing, and no block
  EXPECT_TRUE(events.empty());
  const int writer = ::open(fifo.path.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(writer, 0);
  const std::string lines = "press\nhello\nrelease\n1\n";
  ASSERT_EQ(::write(writer, lines.data(), lines.size()), static_cast<ssize_t>(lines.size()));
  auto n = (*sw)->poll(events);
  ASSERT_TRUE(n) << n.error().message;
  ASSERT_EQ(*n, 3u);
  EXPECT_TRUE(events[0].pressed);
  EXPECT_FALSE(events[1].pressed);
  EXPECT_TRUE(events[2].pressed);
  EXPECT_EQ(events[2].sequence, 3u);
  EXPECT_TRUE((*sw)->pressed());
  EXPECT_NE((*sw)->describe().find("1 lines ignored"), std::string::npos) << (*sw)->describe();
  ASSERT_EQ(::write(writer, "0", 1), 1);  // half a line waits for its newline
  events.clear();
  EXPECT_EQ(*(*sw)->poll(events), 0u);
  ASSERT_EQ(::write(writer, "\n", 1), 1);
  EXPECT_EQ(*(*sw)->poll(events), 1u);
  EXPECT_FALSE((*sw)->pressed());
  ::close(writer);
  ASSERT_TRUE((*sw)->stop());
  EXPECT_FALSE((*sw)->poll(events)) << "polling a stopped device is an error";
}

TEST(SampleDriver, BadConfigNamesTheKeyAndAMissingFifoItsPath) {
  auto typo = create("backend: sample\npth: /tmp/x\n");
  ASSERT_FALSE(typo);
  EXPECT_NE(typo.error().message.find("rig.yaml:2: pth: unknown key"), std::string::npos) << typo.error().message;
  auto debounce = create("backend: sample\ndebounce_ms: -3\n");
  ASSERT_FALSE(debounce);
  EXPECT_NE(debounce.error().message.find("debounce_ms: must be within"), std::string::npos);
  auto missing = create("backend: sample\npath: /nonexistent/imp-fifo\n");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/imp-fifo: No such file"), std::string::npos)
      << missing.error().message;
  auto dir = create("backend: sample\npath: /tmp\n");
  ASSERT_FALSE(dir);
  EXPECT_NE(dir.error().message.find("neither a FIFO nor a regular file"), std::string::npos);
}

}  // namespace
}  // namespace imp::drivers::sample
