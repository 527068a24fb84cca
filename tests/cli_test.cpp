// The `imp` binary as a user runs it: exit codes, messages, outputs.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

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

// No camera, HID device or GPIO chip on a CI machine: the probe says so and exits 0.
TEST(Cli, DevicesProbeListsWhatIsPluggedInAndExitsZero) {
  auto r = runImp("devices --probe-only");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  for (const char* section : {"Video devices (V4L2)", "HID devices (hidapi)", "GPIO chips (libgpiod)"})
    EXPECT_NE(r.output.find(section), std::string::npos) << section << "\n" << r.output;
  EXPECT_EQ(r.output.find("rig.devices"), std::string::npos) << "--probe-only skips the configured devices";
  auto j = runImp("devices --json --config " + kConfig);
  EXPECT_EQ(j.exitCode, 0) << j.output;
  EXPECT_EQ(j.output.rfind("{\"configured\": [{\"key\": \"rig.devices.camera\"", 0), 0u) << j.output;
  EXPECT_NE(j.output.find("\"plugged_in\": {\"video\": {\"built\": "), std::string::npos) << j.output;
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
  // --no-degrade: the counts below assume every frame gets every stage, however slow the
  // machine (under ASan the frame budget is missed and hand detection reused otherwise).
  auto r = runImp("run --pace fast --no-degrade --config " + kConfig + " --frames 6 --out " + out.string() +
                  " --record " + (out / "rec").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("6 frames"), std::string::npos) << r.output;
  std::ifstream stats(out / "stats.json");
  std::stringstream text;
  text << stats.rdbuf();
  for (const char* key : {"\"frames\": 6", "\"duration_s\"", "\"stage_ms\"", "\"recorded_frames\": 6",
                          "\"fingertips_found\": 12", "\"interaction_events\": 0", "\"hand\": {", "\"renderer\": \"EGL",
                          "\"cpu_frame_ms\": {\"p50\"", "\"latency_ms\": {\"p50\"", "\"deadline_misses\": "})
    EXPECT_NE(text.str().find(key), std::string::npos) << key << "\n" << text.str();
  EXPECT_TRUE(std::filesystem::exists(out / "frames" / "frame_000000.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "frames" / "frame_000005.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "rec" / "index.csv"));
  EXPECT_TRUE(std::filesystem::exists(out / "contact_sheet.png"));
  ASSERT_TRUE(std::filesystem::exists(out / "frames.avi")) << "every frame goes into the video";
  EXPECT_GT(std::filesystem::file_size(out / "frames.avi"), 6u * 10000u);
  std::filesystem::remove_all(out);
}

// Issue 30: links planted inside --out (frames.avi, a frame's PNG, contact_sheet.png) were
// followed and their targets overwritten. Each is replaced by a file of the run's own (the
// display writes every 5th frame: frame_000000.png is one).
TEST(Cli, RunNeverWritesThroughALinkInItsOutput) {
  const auto out = std::filesystem::temp_directory_path() / ("imp_cli_links_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out / "frames");
  const auto victim = std::filesystem::temp_directory_path() / ("imp_cli_victim_" + std::to_string(::getpid()));
  std::ofstream(victim) << "keep me";
  for (const char* name : {"frames.avi", "frames/frame_000000.png", "contact_sheet.png", "stats.json"})
    std::filesystem::create_symlink(victim, out / name);
  auto r = runImp("run --pace fast --config " + kConfig + " --frames 4 --out " + out.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::ifstream in(victim);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "keep me");
  for (const char* name : {"frames.avi", "frames/frame_000000.png", "contact_sheet.png", "stats.json"}) {
    EXPECT_FALSE(std::filesystem::is_symlink(out / name)) << name;
    EXPECT_GT(std::filesystem::file_size(out / name), 100u) << name;
  }
  std::filesystem::remove_all(out);
  std::filesystem::remove(victim);
}

TEST(Cli, BenchPipelinePrintsTheDeadlineFiguresAsJson) {
  const auto out = std::filesystem::temp_directory_path() / ("imp_bench_pipeline_" + std::to_string(::getpid()));
  auto r = runImp("bench pipeline --json --frames 8 --budget-hz 90 --config " + kConfig + " --out " + out.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* key : {"\"frames\": 8,", "\"budget_ms\": 11.11", "\"deadline_misses\": ", "\"cpu_frame_ms\": {",
                          "\"latency_ms\": {", "\"render\": {\"p50\"", "OpenGL ES"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
  EXPECT_TRUE(std::filesystem::exists(out / "pipeline_frame_times.png"));
  std::filesystem::remove_all(out);
}

TEST(Cli, BenchVisionPrintsTheFiguresAsJson) {
  // 35 frames reach the first scripted press (power, at 1.0 s).
  auto r = runImp("bench vision --json --frames 35 --config " + kConfig);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* key : {"\"seg_ms\": {\"lut\": ", "\"naive\": ", "\"opencv\": ", "\"seg_bit_equal\": true",
                          "\"tip_us\": {\"window\": ", "\"full\": ", "\"tip_speedup\": ", "\"tip_err_px_p95\": ",
                          "\"presses\": 1,", "\"correct_events\": 1,", "\"spurious_events\": 0"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
}

double jsonNumber(const std::string& text, const std::string& key) {
  const auto at = text.find("\"" + key + "\": ");
  return at == std::string::npos ? -1 : std::atof(text.c_str() + at + key.size() + 4);
}

TEST(Cli, CalibrateColorFromARecordedFrameAndARectangle) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_cli_cal_" + std::to_string(::getpid()));
  // Frame 30 of the scripted scenario: the gloved palm covers (300..350, 345..385).
  auto rec = runImp("run --pace fast --config " + kConfig + " --frames 31 --out " + (dir / "out").string() + " --record " +
                    (dir / "rec").string());
  ASSERT_EQ(rec.exitCode, 0) << rec.output;
  const std::string image = (dir / "rec" / "left" / "000030.png").string();
  auto r = runImp("calibrate color --json --image " + image + " --rect 300 345 50 40 --write " +
                  (dir / "vision.yaml").string() + " --preview " + (dir / "preview.png").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_GT(jsonNumber(r.output, "hit_rate"), 0.95) << r.output;
  EXPECT_LT(jsonNumber(r.output, "false_positive_rate"), 0.005) << r.output;  // the rest of the glove, mostly
  EXPECT_NEAR(jsonNumber(r.output, "glove_pixels"), 2000, 0.5);
  EXPECT_TRUE(std::filesystem::exists(dir / "preview.png"));
  std::ifstream written(dir / "vision.yaml");
  std::stringstream text;
  text << written.rdbuf();
  EXPECT_NE(text.str().find("segmentation:\n  key_hsi: [0.36"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("fingertip:\n  run_px: 6"), std::string::npos) << text.str();
  // The written file is a valid `vision` section: a run with it presses the buttons.
  std::ofstream(dir / "run.yaml") << "rig: !include " << IMP_TEST_CONFIG_DIR << "/sim/rig.yaml\n"
                                  << "board: !include " << IMP_TEST_CONFIG_DIR << "/boards/hot-mixer-desk.yaml\n"
                                  << "prototype: !include " << IMP_TEST_CONFIG_DIR << "/prototypes/hot-mixer.yaml\n"
                                  << "scenario: !include " << IMP_TEST_CONFIG_DIR << "/sim/scenarios/hot-mixer-press.yaml\n"
                                  << "vision: !include vision.yaml\n";
  auto bench = runImp("bench vision --json --frames 2 --config " + (dir / "run.yaml").string());
  EXPECT_EQ(bench.exitCode, 0) << bench.output;
  // Usage errors name what is wrong.
  auto none = runImp("calibrate color --rect 1 1 5 5");
  EXPECT_EQ(none.exitCode, 2);
  EXPECT_NE(none.output.find("--image"), std::string::npos) << none.output;
  auto outside = runImp("calibrate color --image " + image + " --rect 790 590 50 40");
  EXPECT_EQ(outside.exitCode, 2);
  EXPECT_NE(outside.output.find("is not inside"), std::string::npos) << outside.output;
  std::filesystem::remove_all(dir);
}

TEST(Cli, BadVisionConfigExitsTwoNamingTheKey) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_cli_vis_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cfgDir = IMP_TEST_CONFIG_DIR;
  std::ofstream(dir / "bad.yaml") << "rig: !include " << cfgDir << "/sim/rig.yaml\n"
                                  << "board: !include " << cfgDir << "/boards/hot-mixer-desk.yaml\n"
                                  << "prototype: !include " << cfgDir << "/prototypes/hot-mixer.yaml\n"
                                  << "scenario: !include " << cfgDir << "/sim/scenarios/hot-mixer-press.yaml\n"
                                  << "vision:\n  segmentation:\n    key_hsi: [0.37, 0.57, 0.34]\n"
                                  << "    weights: [0.002, 0.04, 0.03]\n    threshold: 1.5\n";
  for (const std::string& cmd : {"run --frames 1 --out " + (dir / "out").string() + " --config ", std::string("bench vision --config ")}) {
    auto r = runImp(cmd + (dir / "bad.yaml").string());
    EXPECT_EQ(r.exitCode, 2) << cmd << r.output;
    EXPECT_NE(r.output.find("bad.yaml:9: vision.segmentation.threshold: must be in (0, 1]"), std::string::npos) << r.output;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

TEST(Cli, TrackPrintsThePoseOfARecordedStereoPair) {
  const auto out = std::filesystem::temp_directory_path() / ("imp_cli_track_" + std::to_string(::getpid()));
  ASSERT_EQ(runImp("run --pace fast --config " + kConfig + " --frames 1 --out " + out.string() + " --record " + (out / "rec").string()).exitCode, 0);
  const std::string rec = (out / "rec").string();
  const std::string board = std::string(IMP_TEST_CONFIG_DIR) + "/boards/hot-mixer-desk.yaml";
  auto r = runImp("track --calib " + rec + "/calibration.yaml --board " + board + " " + rec + "/left/000000.png " + rec +
                  "/right/000000.png");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("\"mode\": \"stereo\""), std::string::npos) << r.output;
  for (const char* key : {"\"R\": [", "\"t\": [", "\"tags\": {\"left\": [", "\"rms_px\"", "\"time_us\""})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
  auto mono = runImp("track --calib " + rec + "/calibration.yaml --board " + board + " " + rec + "/left/000000.png");
  EXPECT_NE(mono.output.find("\"mode\": \"mono-left\""), std::string::npos) << mono.output;
  auto missing = runImp("track --calib " + rec + "/calibration.yaml --board " + board + " /nonexistent.png");
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_NE(missing.output.find("/nonexistent.png: no such image"), std::string::npos) << missing.output;
  auto badCalib = runImp("track --calib " + board + " --board " + board + " " + rec + "/left/000000.png");
  EXPECT_EQ(badCalib.exitCode, 2);
  EXPECT_NE(badCalib.output.find("hot-mixer-desk.yaml"), std::string::npos) << badCalib.output;
  std::filesystem::remove_all(out);
}

}  // namespace

namespace {

// The whole default job: the tracked pose (not ground truth) carries the glove's
// presses to the right buttons, in order, each once.
TEST(Cli, DefaultRunPressesTheScriptedButtonsThroughTheTrackedPose) {
  const auto out = std::filesystem::temp_directory_path() / ("imp_cli_full_" + std::to_string(::getpid()));
  // Every stage on every frame: on a loaded machine the degrade policy would skip the
  // hand stage when it runs late, and a skipped frame may be a press's.
  auto r = runImp("run --pace fast --no-degrade --out " + out.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::string presses;
  for (std::size_t at = 0; (at = r.output.find("button_pressed(", at)) != std::string::npos; ++at)
    presses += r.output.substr(at + 15, r.output.find(')', at) - at - 15) + " ";
  EXPECT_EQ(presses, "power timer_plus timer_plus temp_70 ");
  std::ifstream stats(out / "stats.json");
  std::stringstream text;
  text << stats.rdbuf();
  EXPECT_NE(text.str().find("\"presses_without_control\": 0"), std::string::npos) << text.str();
  // Lost only while the first frames acquire the board: the loop does not risk an
  // unmeasured full-frame search on its first frame but scans tiles until it has tags.
  EXPECT_LE(jsonNumber(text.str(), "lost"), 3) << text.str();
  EXPECT_GE(jsonNumber(text.str(), "stereo"), 180) << text.str();
  std::filesystem::remove_all(out);
}

// ---- `imp calibrate color --live` ---------------------------------------------

// Sets (or, with nullptr, removes) an environment variable for the imp runs of a
// scope: they inherit this process's environment.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) saved_ = old;
    had_ = std::getenv(name) != nullptr;
    if (value != nullptr) setenv(name, value, 1);
    else unsetenv(name);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;
  ~ScopedEnv() {
    if (had_) setenv(name_.c_str(), saved_.c_str(), 1);
    else unsetenv(name_.c_str());
  }

 private:
  std::string name_, saved_;
  bool had_ = false;
};

TEST(Cli, CalibrateColorLiveWithoutADisplaySaysSoAndPointsAtTheHeadlessMode) {
  {
    ScopedEnv noDisplay("DISPLAY", nullptr);
    auto none = runImp("calibrate color --live");
    EXPECT_EQ(none.exitCode, 1) << none.output;
    EXPECT_NE(none.output.find("no display ($DISPLAY is not set)"), std::string::npos) << none.output;
    EXPECT_NE(none.output.find("imp calibrate color --image FILE... --rect"), std::string::npos) << none.output;
  }
  {
    ScopedEnv deadDisplay("DISPLAY", ":4711");  // no server there: said, not Qt's abort
    auto gone = runImp("calibrate color --live");
    EXPECT_EQ(gone.exitCode, 1) << gone.output;
    EXPECT_NE(gone.output.find("the display :4711 does not answer"), std::string::npos) << gone.output;
  }
  auto mixed = runImp("calibrate color --live --image x.png");
  EXPECT_EQ(mixed.exitCode, 2) << mixed.output;
  EXPECT_NE(mixed.output.find("--live reads the camera"), std::string::npos) << mixed.output;
}

// A private X server that picks its own free display number (-displayfd).
class PrivateXvfb {
 public:
  // A display number of its own (not -displayfd: beside the egl display tests' servers
  // that picked :0 and then found no socket), ready once its socket exists.
  PrivateXvfb() {
    if (std::system("command -v Xvfb > /dev/null 2>&1") != 0) return;
    for (int n = 200 + static_cast<int>(getpid() % 100); n < 400; ++n) {
      const std::string socket = "/tmp/.X11-unix/X" + std::to_string(n);
      if (std::filesystem::exists(socket) || std::filesystem::exists("/tmp/.X" + std::to_string(n) + "-lock")) continue;
      std::string name(":");
      name.append(std::to_string(n));  // append(): GCC 12 -Wrestrict
      pid_ = fork();
      if (pid_ == 0) {
        freopen("/dev/null", "w", stderr);
        execlp("Xvfb", "Xvfb", name.c_str(), "-screen", "0", "1280x800x24", "-nolisten", "tcp", nullptr);
        _exit(127);
      }
      for (int i = 0; i < 1000 && !std::filesystem::exists(socket) && waitpid(pid_, nullptr, WNOHANG) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (std::filesystem::exists(socket)) {
        display_ = name;
        return;
      }
      kill(pid_, SIGTERM);  // lost a race for that number, or failed: try the next
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  PrivateXvfb(const PrivateXvfb&) = delete;
  PrivateXvfb& operator=(const PrivateXvfb&) = delete;
  ~PrivateXvfb() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
  }
  const std::string& display() const { return display_; }  // empty: no server

 private:
  pid_t pid_ = -1;
  std::string display_;
};

// The preview window for real, on the sim rig: a few frames, then space (sample),
// s (save) and q (quit) as scripted keys.
TEST(Cli, CalibrateColorLiveOpensThePreviewSamplesSavesAndQuits) {
  if (std::system("command -v Xvfb > /dev/null 2>&1") != 0) GTEST_SKIP() << "Xvfb is not installed (apt-get install xvfb)";
  PrivateXvfb x;
  ASSERT_FALSE(x.display().empty()) << "Xvfb did not start";
  const auto dir = std::filesystem::temp_directory_path() / ("imp_cli_live_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "vision.yaml").string();
  ScopedEnv display("DISPLAY", x.display().c_str());
  ScopedEnv qt("QT_QPA_PLATFORM", "xcb");
  auto r = runImp("calibrate color --live --keys ' sq' --rect 520 350 10 10 --write " + out);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("1 sample(s)"), std::string::npos) << r.output;
  std::ifstream written(out);
  std::stringstream text;
  text << written.rdbuf();
  EXPECT_NE(text.str().find("from 1 live sample(s)"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("segmentation:\n  key_hsi: ["), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("fingertip:\n  run_px: "), std::string::npos) << text.str();
  std::filesystem::remove_all(dir);
}

// The frame tables a person wiring Simulink's TCP/IP blocks needs, from the prototype file.
TEST(Cli, BehaviorLayoutPrintsBothFramesFromElementOne) {
  auto r = runImp("behavior layout " + std::string(IMP_TEST_CONFIG_DIR) + "/prototypes/hot-mixer.yaml");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("wire format: raw: double, big-endian"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(16 elements, 128 bytes)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(23 elements, 184 bytes)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1    mode "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("23   timer "), std::string::npos) << r.output;
  auto missing = runImp("behavior layout /nonexistent.yaml");
  EXPECT_EQ(missing.exitCode, 2) << missing.output;
}

// A bad behaviour section stops the run before it starts (exit 2, naming the key), rather
// than letting it go on without a model.
TEST(Cli, ABadTcpSectionIsAUsageErrorNamingTheKey) {
  const auto dir = std::filesystem::temp_directory_path() / ("imp_cli_tcp_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ifstream in(std::string(IMP_TEST_CONFIG_DIR) + "/prototypes/hot-mixer.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto at = text.find("element: double");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 15, "element: int16");
  std::ofstream(dir / "proto.yaml") << text;
  std::ofstream(dir / "run.yaml") << "rig: !include " << IMP_TEST_CONFIG_DIR << "/sim/rig.yaml\n"
                                  << "board: !include " << IMP_TEST_CONFIG_DIR << "/boards/hot-mixer-desk.yaml\n"
                                  << "prototype: !include " << (dir / "proto.yaml").string() << "\n"
                                  << "scenario: !include " << IMP_TEST_CONFIG_DIR << "/sim/scenarios/hot-mixer-press.yaml\n";
  auto r = runImp("run --frames 2 --config " + (dir / "run.yaml").string() + " --out " + (dir / "out").string());
  std::filesystem::remove_all(dir);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("proto.yaml:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("prototype.behavior.tcp.element: unknown element type 'int16'"), std::string::npos)
      << r.output;
}

}  // namespace
