// Issue 17's careless and hostile inputs, each once: a clear error with exit 2 naming
// the file, key or option, or the right result - never a crash, a hang or silence.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "tests/run_imp.hpp"

namespace imp::test {
namespace {

namespace fs = std::filesystem;

std::string configDir() { return IMP_TEST_CONFIG_DIR; }

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A temp dir with copies of the default run's parts; `edit` changes them before the run.
struct RunDir {
  fs::path dir = fs::temp_directory_path() / ("imp_hostile_" + std::to_string(::getpid()));
  RunDir() {
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const char* part : {"sim/rig.yaml", "boards/hot-mixer-desk.yaml", "prototypes/hot-mixer.yaml",
                             "sim/scenarios/hot-mixer-press.yaml", "vision/green-glove.yaml",
                             "calibration/sim-stereo.yaml"})
      fs::copy_file(configDir() + "/" + part, dir / fs::path(part).filename());
    replace("rig.yaml", "../calibration/sim-stereo.yaml", "sim-stereo.yaml");
    writeRun("");
  }
  ~RunDir() { fs::remove_all(dir); }
  void replace(const std::string& file, const std::string& from, const std::string& to) {
    std::string text = readFile(dir / file);
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from << " in " << file;
    text.replace(at, from.size(), to);
    std::ofstream(dir / file) << text;
  }
  // The run config with `extra` top-level lines appended.
  void writeRun(const std::string& extra) {
    std::ofstream(dir / "run.yaml") << "rig: !include rig.yaml\nboard: !include hot-mixer-desk.yaml\n"
                                       "prototype: !include hot-mixer.yaml\nscenario: !include hot-mixer-press.yaml\n"
                                       "vision: !include green-glove.yaml\n"
                                    << extra;
  }
  Outcome run(const std::string& args = "--frames 2") {
    return runImp("run --config " + (dir / "run.yaml").string() + " --out " + (dir / "out").string() + " " + args);
  }
};

void expectUsageError(const Outcome& r, const std::string& message) {
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << "expected: " << message << "\n" << r.output;
}

TEST(HostileInput, FrameCountsOutOfRangeAreUsageErrors) {
  expectUsageError(runImp("run --frames -5"), "--frames");
  expectUsageError(runImp("run --frames 99999999999999999999"), "--frames");
  expectUsageError(runImp("run --frames 100000000000"), "--frames");
  RunDir d;
  d.writeRun("run: {frames: 0}\n");
  expectUsageError(d.run(""), "run.frames: must be within [1, 1000000000]");
  d.writeRun("run: {frames: -1}\n");
  expectUsageError(d.run(""), "run.frames: must be within");
  d.writeRun("run: {budget_hz: 1e308}\n");
  expectUsageError(d.run(), "run.budget_hz: must be within [1, 1000] Hz");
  for (const char* hz : {"0", "-1", "nan", "inf"})
    expectUsageError(runImp(std::string("bench pipeline --frames 2 --budget-hz ") + hz), "--budget-hz");
}

// Issue 30: `imp daemon` read run: apart and started on `run.frames: banana`, which imp run
// refuses; both go through one reader now and refuse it the same way.
TEST(HostileInput, TheDaemonRefusesTheRunSectionImpRunRefuses) {
  RunDir d;
  d.writeRun("run: {frames: banana}\n");
  expectUsageError(d.run(""), "run.frames: expected an integer");
  const Outcome daemon = runImp("daemon --config " + (d.dir / "run.yaml").string() + " --socket " +
                                (d.dir / "ctl.sock").string() + " --out " + (d.dir / "out").string());
  expectUsageError(daemon, "run.frames: expected an integer");
}

TEST(HostileInput, ConfigThatIsNoFileOrTooBigIsRefusedAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  expectUsageError(runImp("run --config /dev/zero"), "/dev/zero: not a regular file");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10)) << "read /dev/zero for ever";
  RunDir d;
  {
    std::ofstream big(d.dir / "big.yaml");
    const std::string line = "# " + std::string(1000, 'x') + "\n";
    for (int i = 0; i < 5000; ++i) big << line;  // 5 MB
  }
  expectUsageError(runImp("run --config " + (d.dir / "big.yaml").string()), "MiB a config file may have");
  d.writeRun("tracking: !include .\n");
  expectUsageError(d.run(), "not a regular file");
}

TEST(HostileInput, EverySectionIsCheckedForItsKeysAndType) {
  RunDir d;
  d.writeRun("trackng: {decimate: 2}\n");
  expectUsageError(d.run(), "run.yaml:6: trackng: unknown key 'trackng'");
  d.writeRun("tracking: [a, b]\n");
  expectUsageError(d.run(), "`tracking:` must be a map");
  d.writeRun("tracking: 5\n");
  expectUsageError(d.run(), "`tracking:` must be a map");
  d.writeRun("render: [1, 2]\n");
  expectUsageError(d.run(), "`render:` must be a map");
  d.writeRun("run: hello\n");
  expectUsageError(d.run(), "run: expected a map (keys: frames, out, budget_hz), not a value");
}

TEST(HostileInput, BoardsAndTrackingNameTheirBadKeys) {
  RunDir d;
  d.replace("hot-mixer-desk.yaml", "family: tag36h11", "family: tag99h99");
  expectUsageError(d.run(), "family: unknown AprilTag family 'tag99h99'");
  RunDir e;
  e.replace("hot-mixer-desk.yaml", "{id: 0,", "{id: 99999,");
  expectUsageError(e.run(), "id: tag id must be within [0, 586] for tag36h11");
  RunDir f;
  f.writeRun("tracking: {family: tag25h9}\n");
  expectUsageError(f.run(), "tracking.family: 'tag25h9' differs from the board's family 'tag36h11'");
}

TEST(HostileInput, AnEventNamingNoControlIsAnError) {
  RunDir d;
  d.replace("hot-mixer.yaml", "    turbo: turbo\n", "    turbo: turbo\n    trubo: turbo\n");
  expectUsageError(d.run(), "prototype.behavior.events.trubo: no control 'trubo'");
}

TEST(HostileInput, CalibrationSizesAndBaselineAreChecked) {
  RunDir d;
  d.replace("sim-stereo.yaml", "image_width: 800", "image_width: 2000000000");
  expectUsageError(d.run(), "image_width: expected an integer within [1, 16384]");
  RunDir e;
  const std::string text = readFile(e.dir / "sim-stereo.yaml");
  const std::regex t(R"(T: !!opencv-matrix\s+rows: 3\s+cols: 1\s+dt: d\s+data: \[[^\]]*\])");
  std::ofstream(e.dir / "sim-stereo.yaml")
      << std::regex_replace(text, t, "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ 0., 0., 0. ]");
  expectUsageError(e.run(), "T: the baseline between the cameras is 0");
}

// Issue 30 (D8): a baseline in millimetres (-64 for -0.064) or 1e300 was read: stereo
// tracking failed silently and export-ros wrote Tx = -35839. Every reader refuses it.
TEST(HostileInput, ABaselineOutsideAnHmdsIsRefused) {
  for (const char* value : {"-64.", "1e300", "0.005"}) {
    RunDir d;
    d.replace("sim-stereo.yaml", "data: [ -0.064, 0., 0. ]", std::string("data: [ ") + value + ", 0., 0. ]");
    expectUsageError(d.run(), "sim-stereo.yaml: T: the baseline between the cameras is ");
    expectUsageError(d.run(), "expected |T| in (0.01, 0.5] m");
    const Outcome ros = runImp("calibrate export-ros --calib " + (d.dir / "sim-stereo.yaml").string() + " --out " +
                               (d.dir / "ros").string());
    expectUsageError(ros, "T: the baseline between the cameras is ");
    EXPECT_FALSE(fs::exists(d.dir / "ros/right.yaml")) << value;
  }
  RunDir ok;
  EXPECT_EQ(ok.run().exitCode, 0) << "the sim rig's 64 mm is an HMD's";
}

// Issue 30 (D6): the file display's dir: and video: wrote wherever they pointed (/etc, ../..),
// though the docs put both under --out. Each is refused naming its key.
TEST(HostileInput, TheFileDisplaysPathsStayUnderOut) {
  const fs::path outside = fs::temp_directory_path() / ("imp_hostile_outside_" + std::to_string(::getpid()));
  RunDir d;
  d.replace("rig.yaml", "dir: frames", "dir: " + outside.string());
  expectUsageError(d.run(), "rig.devices.display.dir: '" + outside.string() + "' is not relative");
  RunDir e;
  e.replace("rig.yaml", "video: frames.avi", "video: ../../outside.avi");
  expectUsageError(e.run(), "rig.devices.display.video: '../../outside.avi' has a '..' component");
  RunDir f;
  fs::create_directories(outside);
  fs::create_directories(f.dir / "out");
  fs::create_directory_symlink(outside, f.dir / "out/frames");
  const Outcome linked = f.run();
  EXPECT_NE(linked.exitCode, 0) << linked.output;
  EXPECT_NE(linked.output.find("outside --out"), std::string::npos) << linked.output;
  EXPECT_TRUE(fs::is_empty(outside)) << "a frame was written through the link";
  fs::remove_all(outside);
}

TEST(HostileInput, AModelFileThatIsADirectoryNamesTheKey) {
  RunDir d;
  d.writeRun("render: {model: {file: " + d.dir.string() + "}}\n");
  expectUsageError(d.run(), "render.model.file: '");
}

TEST(HostileInput, ABrokenGltfBodyNamesTheKey) {
  RunDir d;
  std::ofstream(d.dir / "bad.glb") << "glTF but not really";
  d.writeRun("render: {model: {file: " + (d.dir / "bad.glb").string() + "}}\n");
  expectUsageError(d.run(), "render.model.file: ");
  expectUsageError(d.run(), "not a valid glTF 2.0 file");
}

// Ctrl-C and SIGTERM end the run as its last frame would: stats.json is written, the video
// is closed with its index, and the FMU's unpacked folder is removed.
TEST(HostileInput, SigtermEndsARunCleanlyWithItsStats) {
  RunDir d;
  const std::string imp = std::string(IMP_BINARY_DIR) + "/runtime/app/imp";
  const std::string out = (d.dir / "out").string(), cfg = (d.dir / "run.yaml").string();
  const pid_t child = fork();
  fs::create_directories(d.dir / "tmp");
  if (child == 0) {
    setenv("TMPDIR", (d.dir / "tmp").c_str(), 1);
    freopen((d.dir / "log").c_str(), "w", stderr);
    freopen((d.dir / "stdout").c_str(), "w", stdout);
    execl(imp.c_str(), imp.c_str(), "run", "--config", cfg.c_str(), "--out", out.c_str(), "--frames", "100000",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until frames are being written, then stop it.
  // (Frames are named by camera sequence, which skips dropped frames: count them.)
  const auto written = [&] {
    std::error_code ec;
    const fs::directory_iterator it(d.dir / "out" / "frames", ec);
    return ec ? 0 : std::distance(fs::begin(it), fs::end(it));
  };
  for (int i = 0; i < 600 && written() < 10; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(kill(child, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << readFile(d.dir / "log");
  EXPECT_TRUE(fs::exists(d.dir / "out" / "stats.json")) << readFile(d.dir / "log");
  EXPECT_NE(readFile(d.dir / "log").find("stopped by a signal after"), std::string::npos) << readFile(d.dir / "log");
  EXPECT_NE(readFile(d.dir / "out" / "stats.json").find("\"frames\""), std::string::npos);
  EXPECT_TRUE(fs::is_empty(d.dir / "tmp")) << "the FMU's temp folder is left behind";
  const Outcome video = runImp("recover-video " + (d.dir / "out" / "frames.avi").string());
  EXPECT_NE(video.output.find("was closed properly"), std::string::npos) << video.output;
}

}  // namespace
}  // namespace imp::test
