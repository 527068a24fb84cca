#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/core/config_files.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "tests/yaml_bomb.hpp"

namespace imp {
namespace {

class YamlLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("imp_yaml_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_ / "sub");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::filesystem::path dir_;
};

TEST_F(YamlLoader, IncludesResolveRelativeToTheIncludingFile) {
  write("sub/rig.yaml", "devices:\n  camera: {backend: sim}\n");
  const std::string main = write("main.yaml", "# run\nrig: !include sub/rig.yaml\nrun: {frames: 3}\n");
  auto config = config::loadYaml(main);
  ASSERT_TRUE(config) << config.error().message;
  auto backend = config->atPath({"rig", "devices", "camera"}).value()->at("backend").value();
  EXPECT_EQ(backend->as<std::string>().value(), "sim");
  EXPECT_NE(backend->file().find("sub/rig.yaml"), std::string::npos);
  EXPECT_EQ(backend->line(), 2);
  EXPECT_EQ(backend->path(), "rig.devices.camera.backend");
}

TEST_F(YamlLoader, SyntaxErrorsNameFileAndLine) {
  const std::string bad = write("bad.yaml", "a: 1\nb: [1, 2\n");
  auto config = config::loadYaml(bad);
  ASSERT_FALSE(config);
  EXPECT_NE(config.error().message.find("bad.yaml:"), std::string::npos);
  EXPECT_NE(config.error().message.find("YAML syntax error"), std::string::npos);
}

TEST_F(YamlLoader, IncludeCyclesAndMissingFilesAreErrors) {
  write("a.yaml", "x: !include b.yaml\n");
  write("b.yaml", "y: !include a.yaml\n");
  auto cycle = config::loadYaml((dir_ / "a.yaml").string());
  ASSERT_FALSE(cycle);
  EXPECT_NE(cycle.error().message.find("cycle"), std::string::npos);
  const std::string missing = write("m.yaml", "rig: !include nowhere.yaml\n");
  auto m = config::loadYaml(missing);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("m.yaml:1: rig"), std::string::npos);
  EXPECT_NE(m.error().message.find("nowhere.yaml"), std::string::npos);
}

TEST_F(YamlLoader, DuplicateKeysAreRejected) {
  auto config = config::parseYaml("a: 1\na: 2\n", "dup.yaml");
  ASSERT_FALSE(config);
  EXPECT_NE(config.error().message.find("dup.yaml:2: duplicate key 'a'"), std::string::npos);
}

// Build §2 of issue 30: every parser of recursive text bounded in depth and expansion. Nine
// levels of nine aliases make 387 million values from 300 bytes; 500 levels of nesting
// are past any config.
TEST_F(YamlLoader, AliasBombsAndDeepNestingAreRefused) {
  const std::string bomb = imp::test::yamlAliasBomb(9);
  auto expanded = config::parseYaml(bomb, "bomb.yaml");
  ASSERT_FALSE(expanded);
  EXPECT_NE(expanded.error().message.find("bomb.yaml: more than 1000000 values once its aliases are expanded"),
            std::string::npos)
      << expanded.error().message;
  auto deep = config::parseYaml(std::string(500, '[') + std::string(500, ']'), "deep.yaml");
  ASSERT_FALSE(deep);
  EXPECT_NE(deep.error().message.find("deep.yaml"), std::string::npos) << deep.error().message;
  EXPECT_TRUE(config::parseYaml("a: &x {b: [1, 2]}\nc: *x\n", "alias.yaml")) << "an alias as such is fine";
}

TEST(EmbeddedConfig, TheDefaultRunAndItsIncludesAreInTheBinary) {
  auto config = config::loadYaml(config::kDefaultConfig);
  ASSERT_TRUE(config) << config.error().message;
  EXPECT_TRUE(config->atPath({"rig", "devices", "camera"}));
  EXPECT_TRUE(config->atPath({"prototype", "controls", "buttons"}));
  EXPECT_TRUE(config->atPath({"scenario", "switch", "presses"}));
}

}  // namespace
}  // namespace imp
