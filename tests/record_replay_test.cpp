#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "runtime/pipeline/raw_recording.hpp"
#include "runtime/pipeline/recorder.hpp"
#include "sim_devices/register_cameras.hpp"
#include "sim_devices/register_inputs.hpp"
#include "sim_devices/replay_camera.hpp"
#include "sim_devices/replay_inputs.hpp"
#include "test_config.hpp"

namespace imp {
namespace {

bool samePixels(const ImageView& a, const ImageView& b) {
  if (a.width != b.width || a.height != b.height || a.format != b.format) return false;
  const std::size_t rowBytes = static_cast<std::size_t>(a.width) * bytesPerPixel(a.format);
  for (int y = 0; y < a.height; ++y)
    if (std::memcmp(a.row(y), b.row(y), rowBytes) != 0) return false;
  return true;
}

class RecordReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (std::filesystem::temp_directory_path() / ("imp_rec_" + std::to_string(::getpid()))).string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // The default config's simulated camera, started (its context lives with the fixture).
  std::unique_ptr<StereoCamera> startedSim() {
    const ParamNode config = test::loadDefaultConfig();
    sim::registerSimCameras(registry_);
    auto sim = registry_.create<StereoCamera>({"camera", *config.atPath({"rig", "devices", "camera"}).value(), test::withRunConfig(context_, config)});
    if (!sim || !(*sim)->start()) return nullptr;
    return std::move(*sim);
  }
  // Empty left/N.png and right/N.png for N < n: the rows' files are there (their pixels are
  // read only as the replay plays).
  void touchFrames(int n) {
    for (const char* eye : {"left", "right"}) {
      std::filesystem::create_directories(dir_ + "/" + eye);
      for (int i = 0; i < n; ++i) std::ofstream(dir_ + "/" + eye + "/" + std::to_string(i) + ".png");
    }
  }
  std::string dir_;
  DeviceRegistry registry_;
  RigContext context_;
};

TEST_F(RecordReplay, RoundTripKeepsPixelsTimestampsAndSequences) {
  auto sim = startedSim();
  ASSERT_TRUE(sim);
  auto recorder = pipeline::Recorder::open(dir_, sim->calibration());
  ASSERT_TRUE(recorder) << recorder.error().message;

  // Keep the originals: record 4 frames while holding their buffers.
  std::vector<FrameLease> originals;
  for (int i = 0; i < 4; ++i) {
    auto lease = sim->acquire(1'000'000'000);
    ASSERT_TRUE(lease);
    ASSERT_TRUE(recorder->write(**lease));
    originals.push_back(std::move(*lease));
  }
  auto replay = sim::ReplayCamera::open("camera", dir_, false, false, 4);
  ASSERT_TRUE(replay) << replay.error().message;
  EXPECT_EQ((*replay)->calibration().T, sim->calibration().T);
  EXPECT_EQ((*replay)->calibration().left.K, sim->calibration().left.K);
  ASSERT_TRUE((*replay)->start());
  for (const FrameLease& original : originals) {
    auto played = (*replay)->acquire(1'000'000'000);
    ASSERT_TRUE(played) << played.error().message;
    EXPECT_EQ((*played)->sequence, original->sequence);
    EXPECT_EQ((*played)->timestampLeft, original->timestampLeft);
    EXPECT_EQ((*played)->timestampRight, original->timestampRight);
    EXPECT_TRUE(samePixels((*played)->left, original->left));
    EXPECT_TRUE(samePixels((*played)->right, original->right));
  }
  auto end = (*replay)->acquire(1'000'000'000);
  ASSERT_FALSE(end);
  EXPECT_EQ(end.error().code, ErrorCode::NotFound);
}

TEST_F(RecordReplay, CorruptIndexNamesFileAndLine) {
  touchFrames(2);
  std::ofstream(dir_ + "/index.csv") << "sequence,timestamp_left_ns,timestamp_right_ns,dropped_total,left,right\n"
                                     << "0,100,100,0,left/0.png,right/0.png\n"
                                     << "1,abc,200,0,left/1.png,right/1.png\n";
  auto frames = sim::readRecordingIndex(dir_);
  ASSERT_FALSE(frames);
  EXPECT_NE(frames.error().message.find("index.csv:3:"), std::string::npos) << frames.error().message;
  auto missing = sim::ReplayCamera::open("camera", dir_ + "/nothing", false, false, 4);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("index.csv"), std::string::npos);
}

// Issue 30 (D7): 1e17 ns added to a row's timestamps played as "no frame within the
// timeout ... 4.9e-07 fps", naming neither file nor line; timestamps running backwards passed.
TEST_F(RecordReplay, TimestampsThatJumpOrGoBackAreRefusedNamingTheLine) {
  touchFrames(3);
  const std::string header = "sequence,timestamp_left_ns,timestamp_right_ns,dropped_total,left,right\n";
  std::ofstream(dir_ + "/index.csv") << header << "0,1000000000,1000000100,0,left/0.png,right/0.png\n"
                                     << "1,1033333333,1033333433,0,left/1.png,right/1.png\n"
                                     << "2,100000001066666666,100000001066666766,0,left/2.png,right/2.png\n";
  auto jump = sim::ReplayCamera::open("camera", dir_, false, true, 4);
  ASSERT_FALSE(jump);
  EXPECT_EQ(jump.error().message, dir_ + "/index.csv:4: timestamp_left_ns jumps by 1e+17 ns (3.17 years) from the "
                                         "row before; frames more than 60 s apart are refused");
  std::ofstream(dir_ + "/index.csv") << header << "0,1000000000,1000000100,0,left/0.png,right/0.png\n"
                                     << "1,900000000,1033333433,0,left/1.png,right/1.png\n";
  auto back = sim::readRecordingIndex(dir_);
  ASSERT_FALSE(back);
  EXPECT_EQ(back.error().message, dir_ + "/index.csv:3: timestamp_left_ns 900000000 is not after 1000000000 of the "
                                         "row before: timestamps must increase");
  std::ofstream(dir_ + "/index.csv") << header << "0,1000000000,1000000100,0,left/0.png,right/0.png\n"
                                     << "1,60000000000,60000000100,0,left/1.png,right/1.png\n";
  EXPECT_TRUE(sim::readRecordingIndex(dir_)) << "a pause of 59 s is a recording's, not a corrupt row";
}

// Issue 30, hostile pass 3, case 15: a row's `left` of `../outside_secret.png` was read from
// outside the recording without a word, an absolute path and a missing file only failed
// (as a runtime warning) once played. Each is refused as index.csv is read, naming its line.
TEST_F(RecordReplay, FramePathsOutsideTheRecordingOrMissingAreRefusedNamingTheLine) {
  touchFrames(2);
  const std::string outside = dir_ + "_outside.png";
  std::ofstream(outside) << "secret";
  std::filesystem::create_symlink(outside, dir_ + "/left/link.png");
  const std::string header = "sequence,timestamp_left_ns,timestamp_right_ns,dropped_total,left,right\n";
  const std::string first = "0,1000000000,1000000100,0,left/0.png,right/0.png\n";
  const std::pair<std::string, std::string> rows[] = {
      {"1,1033333333,1033333433,0,../" + std::filesystem::path(outside).filename().string() + ",right/1.png",
       ":3: left '../" + std::filesystem::path(outside).filename().string() +
           "': not a path inside the recording (absolute, or with '..')"},
      {"1,1033333333,1033333433,0,left/1.png," + outside, ":3: right '" + outside + "': not a path inside the recording (absolute, or with '..')"},
      {"1,1033333333,1033333433,0,left/link.png,right/1.png", ":3: left 'left/link.png': a link that leads out of the recording"},
      {"1,1033333333,1033333433,0,left/7.png,right/1.png", ":3: left 'left/7.png': no such file in the recording"},
      {"1,1033333333,1033333433,0,left,right/1.png", ":3: left 'left': not a regular file"}};
  for (const auto& [row, message] : rows) {
    std::ofstream(dir_ + "/index.csv") << header << first << row << "\n";
    auto frames = sim::readRecordingIndex(dir_);
    ASSERT_FALSE(frames) << row;
    EXPECT_EQ(frames.error().message, dir_ + "/index.csv" + message);
  }
  std::ofstream(dir_ + "/index.csv") << header << first << "1,1033333333,1033333433,0,left/1.png,right/./1.png\n";
  EXPECT_TRUE(sim::readRecordingIndex(dir_));
  std::filesystem::remove(outside);
}

// A link planted as left/ is refused, not followed: the frames would land outside the
// recording (issue 30, hostile pass 4, case 28).
TEST_F(RecordReplay, RecorderRefusesAFolderLinkAtLeft) {
  auto sim = startedSim();
  ASSERT_TRUE(sim);
  const std::string outside = dir_ + "_elsewhere";
  std::filesystem::create_directories(outside);
  std::filesystem::create_directories(dir_);
  std::filesystem::create_directory_symlink(outside, dir_ + "/left");
  auto recorder = pipeline::Recorder::open(dir_, sim->calibration());
  ASSERT_FALSE(recorder);
  EXPECT_NE(recorder.error().message.find(dir_ + "/left: is a link"), std::string::npos) << recorder.error().message;
  EXPECT_TRUE(std::filesystem::is_empty(outside));
  std::filesystem::remove_all(outside);
}

// The glove's presses and the knob's turns come back in the frames they were read in:
// what a replayed study session needs to press the same controls at the same moments.
TEST_F(RecordReplay, InputsComeBackWithTheirFrames) {
  const ParamNode config = test::loadDefaultConfig();
  DeviceRegistry registry;
  sim::registerSimCameras(registry);
  sim::registerSimInputs(registry);
  RigContext recordContext;
  auto sim = registry.create<StereoCamera>({"camera", *config.atPath({"rig", "devices", "camera"}).value(), test::withRunConfig(recordContext, config)});
  ASSERT_TRUE(sim);
  ASSERT_TRUE((*sim)->start());
  auto opened = pipeline::Recorder::open(dir_, (*sim)->calibration());
  ASSERT_TRUE(opened);
  auto recorder = std::make_optional(std::move(*opened));
  const std::vector<SwitchEvent> press{{1000, true, 1}}, release{{2000, false, 2}};
  const std::vector<EncoderEvent> turn{{1500, 4, 4, 0.2617993877991494, 1}};
  for (std::uint64_t i = 0; i < 3; ++i) {
    auto lease = (*sim)->acquire(1'000'000'000);
    ASSERT_TRUE(lease);
    ASSERT_TRUE(recorder->write(**lease));
    const std::uint64_t seq = (*lease)->sequence;
    if (i == 1) {
      ASSERT_TRUE(recorder->writeInputs(seq, press, turn));
    }
    if (i == 2) {
      ASSERT_TRUE(recorder->writeInputs(seq, release, {}));
    }
  }
  recorder.reset();  // flushed and closed

  RigContext replayContext;
  ParamNode cam = ParamNode::map("rig.yaml", 1, "rig.devices.camera");
  cam.set("backend", ParamNode::scalar("replay", "rig.yaml", 1, "rig.devices.camera.backend"));
  cam.set("dir", ParamNode::scalar(dir_, "rig.yaml", 1, "rig.devices.camera.dir"));
  ParamNode sw = cam, enc = cam;
  auto camera = registry.create<StereoCamera>({"camera", cam, replayContext});
  auto glove = registry.create<Switch>({"switch", sw, replayContext});
  auto knob = registry.create<Encoder>({"encoder", enc, replayContext});
  ASSERT_TRUE(camera) << camera.error().message;
  ASSERT_TRUE(glove) << glove.error().message;
  ASSERT_TRUE(knob) << knob.error().message;
  for (auto* d : std::initializer_list<Device*>{camera->get(), glove->get(), knob->get()}) ASSERT_TRUE(d->start());
  std::vector<std::size_t> presses, turns;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE((*camera)->acquire(1'000'000'000));
    std::vector<SwitchEvent> s;
    std::vector<EncoderEvent> e;
    ASSERT_TRUE((*glove)->poll(s));
    ASSERT_TRUE((*knob)->poll(e));
    presses.push_back(s.size());
    turns.push_back(e.size());
    if (i == 1) {
      ASSERT_EQ(s.size(), 1u);
      EXPECT_TRUE(s[0].pressed);
      EXPECT_EQ(s[0].timestamp, 1000);
      ASSERT_EQ(e.size(), 1u);
      EXPECT_EQ(e[0].count, 4);
      EXPECT_DOUBLE_EQ(e[0].angleRad, 0.2617993877991494);
      EXPECT_TRUE((*glove)->pressed());
    }
  }
  EXPECT_EQ(presses, (std::vector<std::size_t>{0, 1, 1}));
  EXPECT_EQ(turns, (std::vector<std::size_t>{0, 1, 0}));
  EXPECT_FALSE((*glove)->pressed());

  std::ofstream(dir_ + "/inputs.csv", std::ios::app) << "9,switch,abc,1,0,0,0,3\n5,switch,1,1,0,0,0,4\n";
  auto bad = sim::readRecordedInputs(dir_);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("inputs.csv:5:"), std::string::npos) << bad.error().message;
}

// A session's raw/ (issue 27): made at the session's first frame, not before, in the
// layout the replay reads; a folder it cannot make stops it with the reason, never the run.
TEST_F(RecordReplay, ARawRecordingStartsAtItsFirstFrameAndStopsWithItsFailure) {
  auto sim = startedSim();
  ASSERT_TRUE(sim);
  pipeline::RawRecording raw(dir_ + "/raw");
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/raw")) << "nothing before the first frame";
  const std::vector<SwitchEvent> press{{1000, true, 1}};
  std::vector<std::uint64_t> sequences;
  for (int i = 0; i < 3; ++i) {
    auto lease = sim->acquire(1'000'000'000);
    ASSERT_TRUE(lease);
    sequences.push_back((*lease)->sequence);
    const std::span<const SwitchEvent> presses = i == 1 ? std::span<const SwitchEvent>(press) : std::span<const SwitchEvent>();
    EXPECT_TRUE(raw.add({**lease, presses, {}, sim->calibration()}));
  }
  EXPECT_EQ(raw.frames(), 3u);
  EXPECT_FALSE(raw.failure());
  auto frames = sim::readRecordingIndex(dir_ + "/raw");
  ASSERT_TRUE(frames) << frames.error().message;
  ASSERT_EQ(frames->size(), 3u);
  EXPECT_EQ(frames->front().sequence, sequences.front());
  auto inputs = sim::readRecordedInputs(dir_ + "/raw");
  ASSERT_TRUE(inputs) << inputs.error().message;
  ASSERT_EQ(inputs->size(), 1u);
  EXPECT_EQ(inputs->front().frame, sequences[1]);

  std::ofstream(dir_ + "/file") << "x";  // a folder cannot be made under a file
  pipeline::RawRecording blocked(dir_ + "/file/raw");
  auto lease = sim->acquire(1'000'000'000);
  ASSERT_TRUE(lease);
  EXPECT_FALSE(blocked.add({**lease, {}, {}, sim->calibration()}));
  ASSERT_TRUE(blocked.failure());
  EXPECT_NE(blocked.failure()->find(dir_ + "/file/raw"), std::string::npos) << *blocked.failure();
  EXPECT_TRUE(blocked.add({**lease, {}, {}, sim->calibration()})) << "told once, by the call that stopped it";
}

}  // namespace
}  // namespace imp
