// `imp capture-scene` as a user runs it: headless from a recording of the sim rig
// (`imp run --record`), and live from the rig; the dataset it writes loads, its poses
// are the tracked ones (checked here against the simulator's head trajectory), and its
// previews and coverage map are there. Bad inputs are errors naming what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "runtime/core/yaml_loader.hpp"
#include "runtime/ibr/scene_dataset.hpp"
#include "run_imp.hpp"
#include "sim_devices/trajectory.hpp"
#include "test_config.hpp"

namespace imp {
namespace {

namespace fs = std::filesystem;

class CaptureSceneCli : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = (fs::path(::testing::TempDir()) / ("imp_capture_" + std::to_string(::getpid()))).string();
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string config() const { return test::configPath("sim/vhmr-capture.yaml"); }
  std::string root_;
};

// Recording frame timestamps -> sequence numbers (index.csv), so that a dataset
// timestamp names its sim time: sequence / fps.
std::map<long long, long long> sequencesOf(const std::string& recording) {
  std::ifstream in(recording + "/index.csv");
  std::map<long long, long long> out;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string seq, tl;
    std::getline(ss, seq, ',');
    std::getline(ss, tl, ',');
    out[std::stoll(tl)] = std::stoll(seq);
  }
  return out;
}

TEST_F(CaptureSceneCli, CapturesFromARecordingHeadlessWithTrackedPoses) {
  const std::string rec = root_ + "/rec", ds = root_ + "/scene";
  const test::Outcome recorded = test::runImp("run --config " + config() + " --frames 70 --pace fast --out " + root_ +
                                              "/run --record " + rec);
  ASSERT_EQ(recorded.exitCode, 0) << recorded.output;
  const test::Outcome captured =
      test::runImp("capture-scene --config " + config() + " --from " + rec + " --out " + ds + " --preview-every 30");
  ASSERT_EQ(captured.exitCode, 0) << captured.output;
  EXPECT_NE(captured.output.find("images kept from 70 frames"), std::string::npos) << captured.output;
  auto dataset = ibr::SceneDataset::load(ds);
  ASSERT_TRUE(dataset) << dataset.error().message;
  EXPECT_GE(dataset->views.size(), 8u);  // 2.3 s of a 32 cm sweep, a view every 3 cm
  for (const char* file : {"/coverage.png", "/preview.png", "/preview/frame_000000.png"})
    EXPECT_TRUE(fs::exists(ds + file)) << file;
  // The stored poses are the tracker's: within millimetres of where the sim head was.
  auto scenario = config::loadYaml(test::configPath("sim/scenarios/haptic-desk-capture.yaml"));
  ASSERT_TRUE(scenario) << scenario.error().message;
  auto head = sim::CameraTrajectory::parse(**scenario->atPath({"head", "keyframes"}));
  ASSERT_TRUE(head) << head.error().message;
  const auto sequences = sequencesOf(rec);
  for (const ibr::CapturedView& v : dataset->views) {
    ASSERT_TRUE(sequences.count(v.timestamp)) << v.timestamp;
    const Eigen::Isometry3d truth = head->T_world_cam(sequences.at(v.timestamp) / 30.0);
    const Eigen::Isometry3d tracked = v.T_cam_board.inverse();
    EXPECT_LT((tracked.translation() - truth.translation()).norm(), 0.005) << v.file;
    EXPECT_LT(Eigen::AngleAxisd(tracked.linear().transpose() * truth.linear()).angle(), 0.01) << v.file;
    EXPECT_EQ(v.eye, 0);
  }
  // A finished dataset is not overwritten.
  const test::Outcome again = test::runImp("capture-scene --config " + config() + " --from " + rec + " --out " + ds);
  EXPECT_NE(again.exitCode, 0);
  EXPECT_NE(again.output.find("already holds a scene capture"), std::string::npos) << again.output;
}

TEST_F(CaptureSceneCli, CapturesLiveFromTheRigsCamera) {
  const std::string ds = root_ + "/live";
  const test::Outcome captured = test::runImp("capture-scene --config " + config() + " --frames 12 --eyes both --out " +
                                              ds + " --preview-every 6");
  ASSERT_EQ(captured.exitCode, 0) << captured.output;
  auto dataset = ibr::SceneDataset::load(ds);
  ASSERT_TRUE(dataset) << dataset.error().message;
  bool right = false;
  for (const ibr::CapturedView& v : dataset->views) right = right || v.eye == 1;
  EXPECT_TRUE(right) << "--eyes both stores right-eye images too";
}

TEST_F(CaptureSceneCli, BadInputsAreNamed) {
  const test::Outcome noRecording =
      test::runImp("capture-scene --config " + config() + " --from " + root_ + "/none --out " + root_ + "/x");
  EXPECT_EQ(noRecording.exitCode, 2) << noRecording.output;
  EXPECT_NE(noRecording.output.find("none/index.csv"), std::string::npos) << noRecording.output;
  const test::Outcome noIbr = test::runImp("capture-scene --config " + test::configPath("sim/hot-mixer.yaml") +
                                           " --frames 1 --out " + root_ + "/y");
  EXPECT_EQ(noIbr.exitCode, 2) << noIbr.output;
  EXPECT_NE(noIbr.output.find("missing required key 'ibr'"), std::string::npos) << noIbr.output;
  const test::Outcome badEyes =
      test::runImp("capture-scene --config " + config() + " --eyes three --frames 1 --out " + root_ + "/z");
  EXPECT_EQ(badEyes.exitCode, 2) << badEyes.output;
  EXPECT_NE(badEyes.output.find("--eyes"), std::string::npos) << badEyes.output;
  // Issue 30: taken from the command line although the config refuses them.
  const std::pair<const char*, const char*> refused[] = {{"--max-images 0", "--max-images: must be 1..2048"},
                                                         {"--min-move-m -1", "--min-move-m: must be a number >= 0"},
                                                         {"--min-turn-deg nan", "--min-turn-deg: must be within [0, 180]"}};
  for (const auto& [option, message] : refused) {
    const test::Outcome r =
        test::runImp("capture-scene --config " + config() + " " + option + " --frames 1 --out " + root_ + "/w");
    EXPECT_EQ(r.exitCode, 2) << option << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << option << ": " << r.output;
  }
}

// The config's run.frames is checked as imp run checks it: -5 was clamped to 1 frame and the
// capture exited 0 (issue 30, hostile pass 4, case 2).
TEST_F(CaptureSceneCli, TheConfigsRunFramesIsCheckedAsImpRunChecksIt) {
  std::ifstream in(config());
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string dir = fs::path(config()).parent_path().string() + "/";
  for (std::size_t at = 0; (at = yaml.find("!include ", at)) != std::string::npos; at += 9) yaml.insert(at + 9, dir);
  const std::size_t frames = yaml.find("frames: 285");
  ASSERT_NE(frames, std::string::npos);
  yaml.replace(frames, 11, "frames: -5");
  const std::string bad = root_ + "/capture-neg.yaml";
  std::ofstream(bad) << yaml;
  const test::Outcome r = test::runImp("capture-scene --config " + bad + " --out " + root_ + "/neg");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("capture-neg.yaml:12: run.frames: must be within [1, 1000000000]"), std::string::npos)
      << r.output;
}

// Issue 30, hostile pass 3, case 19: links to files under --out were replaced, but a link
// planted as OUT/images or OUT/preview (to a folder outside --out) was written through. Each
// is refused before anything is written, as imp run's display refuses one (exit 2).
TEST_F(CaptureSceneCli, AFolderLinkUnderOutIsNotWrittenThrough) {
  const std::string outside = root_ + "/outside";
  fs::create_directories(outside);
  for (const char* folder : {"images", "preview"}) {
    const std::string ds = root_ + "/" + folder + "_ds";
    fs::create_directories(ds);
    fs::create_directory_symlink(outside, ds + "/" + folder);
    const test::Outcome r = test::runImp("capture-scene --config " + config() + " --frames 4 --preview-every 1 --out " + ds);
    EXPECT_EQ(r.exitCode, 2) << folder << ": " << r.output;
    EXPECT_NE(r.output.find(std::string("scene capture ") + folder + "/: " + ds + "/" + folder + " resolves to " +
                            outside + ", outside --out"),
              std::string::npos) << r.output;
    EXPECT_TRUE(fs::is_empty(outside)) << folder;
  }
}

}  // namespace
}  // namespace imp
