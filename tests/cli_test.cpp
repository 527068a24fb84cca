// The `imp` binary as a user runs it: exit codes, messages, outputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/run_imp.hpp"

namespace {

using imp::test::runImp;

const std::string kConfig = std::string(IMP_TEST_CONFIG_DIR) + "/sim/hot-mixer.yaml";

TEST(Cli, VersionAndHelp) {
  auto v = runImp("--version");
  EXPECT_EQ(v.exitCode, 0);
  EXPECT_NE(v.output.find("imp 0."), std::string::npos);
  auto h = runImp("--help");
  EXPECT_EQ(h.exitCode, 0);
  EXPECT_NE(h.output.find("devices"), std::string::npos);
  EXPECT_EQ(runImp("frobnicate").exitCode, 2);
}

TEST(Cli, DevicesListsEveryDeviceOfTheSimRigAsOpened) {
  auto r = runImp("devices --config " + kConfig);
  EXPECT_EQ(r.exitCode, 0) << r.output;
  for (const char* key : {"rig.devices.camera", "rig.devices.switch", "rig.devices.encoder", "rig.devices.haptic",
                          "rig.devices.display"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
  EXPECT_EQ(r.output.find("FAILED"), std::string::npos) << r.output;
}

TEST(Cli, UnknownBackendExitsTwoNamingTheKey) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_cli_cfg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cfgDir = IMP_TEST_CONFIG_DIR;
  std::ofstream(dir / "bad.yaml") << "rig:\n  devices:\n    camera:\n      backend: v4l3\n"
                                  << "board: !include " << cfgDir << "/boards/hot-mixer-desk.yaml\n"
                                  << "prototype: !include " << cfgDir << "/prototypes/hot-mixer.yaml\n"
                                  << "scenario: !include " << cfgDir << "/sim/scenarios/hot-mixer-press.yaml\n";
  auto r = runImp("run --config " + (dir / "bad.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:4: rig.devices.camera.backend: unknown camera backend 'v4l3'"), std::string::npos)
      << r.output;
  auto missing = runImp("run --config " + (dir / "absent.yaml").string());
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_NE(missing.output.find("absent.yaml: no such config file"), std::string::npos) << missing.output;
  std::filesystem::remove_all(dir);
}

TEST(Cli, RunWritesFramesAndStats) {
  const auto out = std::filesystem::temp_directory_path() / ("imp_cli_out_" + std::to_string(::getpid()));
  auto r = runImp("run --config " + kConfig + " --frames 6 --out " + out.string() + " --record " + (out / "rec").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("6 frames"), std::string::npos) << r.output;
  std::ifstream stats(out / "stats.json");
  std::stringstream text;
  text << stats.rdbuf();
  for (const char* key : {"\"frames\": 6", "\"dropped\": 0", "\"duration_s\"", "\"stage_ms\"", "\"recorded_frames\": 6"})
    EXPECT_NE(text.str().find(key), std::string::npos) << key << "\n" << text.str();
  EXPECT_TRUE(std::filesystem::exists(out / "frames" / "frame_000000.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "frames" / "frame_000005.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "rec" / "index.csv"));
  std::filesystem::remove_all(out);
}

}  // namespace
