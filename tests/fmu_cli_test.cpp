// `imp fmu info` and `imp fmu run` as a user runs them: exit codes and the fmusim CSV shape.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "runtime/behavior/tcp_behavior.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "tests/run_imp.hpp"

namespace {

using imp::test::runImp;

const std::string kFmu = std::string(IMP_BINARY_DIR) + "/fmus/hot_mixer.fmu";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) out.push_back(f);
  return out;
}

TEST(FmuCli, InfoListsVariablesAndDefaultExperiment) {
  auto r = runImp("fmu info " + kFmu);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* text : {"hot_mixer (FMI 2.0, co-simulation)", "start 0  stop 10  step 0.01", "knob_angle",
                           "VEL_desired", "led[8]", "input", "output", "parameter"})
    EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
}

TEST(FmuCli, RunWritesFmusimShapedCsv) {
  const auto csv = std::filesystem::temp_directory_path() / ("imp_fmu_run_" + std::to_string(::getpid()) + ".csv");
  auto r = runImp("fmu run " + kFmu + " --stop-time 2 --step 0.1 --set power=1@0.3 --set knob_angle=60 --output " +
                  csv.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::ifstream in(csv);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(split(line));
  std::filesystem::remove(csv);
  ASSERT_EQ(rows.size(), 1u + 21u) << "a header, then one row per step including t0";
  const auto& header = rows[0];
  ASSERT_GE(header.size(), 2u);
  EXPECT_EQ(header[0], "time");
  EXPECT_EQ(header[1], "mode") << "outputs in modelDescription order";
  EXPECT_EQ(header.back(), "job_done");
  EXPECT_EQ(std::find(header.begin(), header.end(), "knob_angle"), header.end()) << "inputs are not columns";
  for (const auto& row : rows) EXPECT_EQ(row.size(), header.size());
  EXPECT_EQ(rows[1][0], "0");
  EXPECT_EQ(rows[21][0], "2");
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  EXPECT_EQ(rows[1][col("OR")], "60") << "an untimed --set is a start value";
  EXPECT_EQ(rows[4][col("mode")], "0");  // t = 0.3: the set applies to the step from 0.3
  EXPECT_EQ(rows[5][col("mode")], "1");
  EXPECT_EQ(rows[21][col("mode")], "2") << "TEST lasts 1.5 s, then ON";
}

TEST(FmuCli, BadFmuOrArgumentsExitTwoWithTheReason) {
  const auto bad = std::filesystem::temp_directory_path() / ("imp_fmu_bad_" + std::to_string(::getpid()) + ".fmu");
  std::ofstream(bad) << "not a zip";
  auto r = runImp("fmu run " + bad.string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("not a valid FMU zip archive"), std::string::npos) << r.output;
  auto i = runImp("fmu info " + bad.string());
  EXPECT_EQ(i.exitCode, 2);
  std::filesystem::remove(bad);
  auto v = runImp("fmu run " + kFmu + " --set nope=1");
  EXPECT_EQ(v.exitCode, 2);
  EXPECT_NE(v.output.find("has no variable 'nope'"), std::string::npos) << v.output;
  auto s = runImp("fmu run " + kFmu + " --set power");
  EXPECT_EQ(s.exitCode, 2);
  EXPECT_NE(s.output.find("expected NAME=VALUE[@TIME]"), std::string::npos) << s.output;
  // Issue 30: these wrote one row and exited 0, reporting t = 0 .. 1e+300 s.
  for (const char* times : {"--stop-time 1e300", "--step 1e-320", "--stop-time 1e300 --step 1e290"}) {
    auto t = runImp("fmu run " + kFmu + " " + times);
    EXPECT_EQ(t.exitCode, 2) << times << ": " << t.output;
    EXPECT_NE(t.output.find("more than 1e9 steps"), std::string::npos) << times << ": " << t.output;
  }
  auto late = runImp("fmu run " + kFmu + " --start-time 1e20 --stop-time 1.000000000000001e20 --step 1");
  EXPECT_EQ(late.exitCode, 2) << late.output;
  EXPECT_NE(late.output.find("below the resolution of the start time"), std::string::npos) << late.output;
}

// A stop time before the start says where it came from: here the FMU's DefaultExperiment,
// not a --stop-time that was never given (issue 30, hostile pass 4, case 5).
TEST(FmuCli, StopTimeBeforeStartNamesWhereItCameFrom) {
  auto r = runImp("fmu run " + kFmu + " --start-time 200");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("hot_mixer.fmu: modelDescription.xml DefaultExperiment stopTime 10 is before the start time 200 "
                          "(--start-time)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("--stop-time"), std::string::npos) << r.output;
}

// A refused run leaves the --output file it was given as it was: the table is put at the name
// only once the run succeeded (issue 30, hostile pass 4, case 6: a typo in --set emptied it).
TEST(FmuCli, RefusedRunLeavesTheOutputFileAlone) {
  const auto csv = std::filesystem::temp_directory_path() / ("imp_fmu_keep_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(csv) << "a,b\n1,2\n";
  auto r = runImp("fmu run " + kFmu + " --set nosuch=1 --output " + csv.string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  std::stringstream kept;
  kept << std::ifstream(csv).rdbuf();
  EXPECT_EQ(kept.str(), "a,b\n1,2\n");
  std::size_t files = 0;  // and no temporary is left beside it
  for (const auto& e : std::filesystem::directory_iterator(csv.parent_path()))
    files += e.path().filename().string().find(csv.stem().string()) != std::string::npos;
  EXPECT_EQ(files, 1u);
  auto ok = runImp("fmu run " + kFmu + " --stop-time 0.2 --step 0.1 --output " + csv.string());
  ASSERT_EQ(ok.exitCode, 0) << ok.output;
  std::string header;
  std::getline(std::ifstream(csv) >> std::ws, header);
  EXPECT_EQ(header.rfind("time,", 0), 0u) << header;
  std::filesystem::remove(csv);
}

}  // namespace

namespace {

TEST(BenchCli, BehaviorJsonHasTheIssueFiguresAndLosesNoEvent) {
  auto r = runImp("bench behavior --json --events 20 --round-trips 50 2>/dev/null");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* key : {"\"step_size_ms\": 10,", "\"fmu_step_ms\": {\"p50\"", "\"fmu_event_to_state_ms\": {\"p50\"", "\"p99\"",
                          "\"tcp_rtt_ms\": {\"p50\"", "\"events_sent\": ", "\"events_lost\": 0,"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
}

}  // namespace

namespace {

// `imp sim-peer` as its own process against a runtime-side TCP link in this one.
TEST(SimPeerCli, PlaysTheMixerOverTheLink) {
  auto cfgNode = imp::config::parseYaml(
      "behavior:\n  kind: tcp\n  tcp: {port: 0, byte_order: big}\n  events: {power: power}\n  states: {mode: mode, timer: timer}\n",
      "test:peer.yaml");
  ASSERT_TRUE(cfgNode);
  auto cfg = imp::behavior::parseBehaviorConfig(**cfgNode->at("behavior"));
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto link = imp::behavior::TcpBehavior::create(*cfg);
  ASSERT_TRUE(link);
  auto& b = **link;
  ASSERT_TRUE(b.start());
  // Raw frames are positional: the peer gets the same event and state lists as this link.
  const auto dir = std::filesystem::temp_directory_path() / ("imp_peer_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "run.yaml") << "prototype:\n  behavior:\n    fmu: " << kFmu
                                  << "\n    tcp: {byte_order: big}\n    events: {power: power}\n    states: {mode: mode, timer: timer}\n";
  imp::test::Outcome peer{-1, ""};
  std::thread t([&] {
    peer = runImp("sim-peer --config " + (dir / "run.yaml").string() + " --port " + std::to_string(b.port()) +
                  " --duration 4");
  });
  auto waitFor = [&](auto pred) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(4);
    imp::behavior::StateSnapshot s;
    while (std::chrono::steady_clock::now() < end) {
      if (b.latest(s) && pred(s)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  };
  EXPECT_TRUE(waitFor([](const auto& s) { return s.values[0] == 0.0; })) << "connected, OFF";
  ASSERT_TRUE(b.send("power"));
  EXPECT_TRUE(waitFor([](const auto& s) { return s.values[0] == 2.0; })) << "TEST then ON";
  t.join();
  b.stop();
  std::filesystem::remove_all(dir);
  EXPECT_EQ(peer.exitCode, 0) << peer.output;
  EXPECT_NE(peer.output.find("1 connections"), std::string::npos) << peer.output;
}

}  // namespace

namespace {

TEST(RunCli, TheDefaultRunStartsTheMixerBehaviourAndABrokenOneStopsTheRunNamingTheKey) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_run_beh_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto ok = runImp("run --pace fast --frames 3 --out " + (dir / "ok").string());
  ASSERT_EQ(ok.exitCode, 0) << ok.output;
  EXPECT_NE(ok.output.find("imp run: behaviour: stopped, "), std::string::npos) << ok.output;

  // The same run with a prototype whose behaviour maps a variable the FMU lacks.
  const std::string cfg = IMP_TEST_CONFIG_DIR;
  std::ifstream protoIn(cfg + "/prototypes/hot-mixer.yaml");
  std::stringstream proto;
  proto << protoIn.rdbuf();
  std::string text = proto.str();
  const auto at = text.find("    power: power\n");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 16, "    power: powr\n");
  std::ofstream(dir / "proto.yaml") << text;
  std::ofstream(dir / "run.yaml") << "rig: !include " << cfg << "/sim/rig.yaml\n"
                                  << "board: !include " << cfg << "/boards/hot-mixer-desk.yaml\n"
                                  << "prototype: !include " << (dir / "proto.yaml").string() << "\n"
                                  << "scenario: !include " << cfg << "/sim/scenarios/hot-mixer-press.yaml\n";
  auto broken = runImp("run --config " + (dir / "run.yaml").string() + " --frames 3 --out " + (dir / "b").string());
  std::filesystem::remove_all(dir);
  // A run without the model it asks for would count presses nobody receives: it stops
  // before it starts, naming the key (a mapping error: exit 2).
  EXPECT_EQ(broken.exitCode, 2) << broken.output;
  EXPECT_NE(broken.output.find("behaviour failed: "), std::string::npos) << broken.output;
  EXPECT_NE(broken.output.find("proto.yaml:"), std::string::npos) << broken.output;
  EXPECT_NE(broken.output.find("prototype.behavior.events.power: FMU"), std::string::npos) << broken.output;
  EXPECT_NE(broken.output.find("has no variable 'powr'"), std::string::npos) << broken.output;
}

}  // namespace
