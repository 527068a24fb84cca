#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "runtime/pipeline/recorder.hpp"
#include "sim_devices/register_cameras.hpp"
#include "sim_devices/replay_camera.hpp"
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
  std::string dir_;
};

TEST_F(RecordReplay, RoundTripKeepsPixelsTimestampsAndSequences) {
  const ParamNode config = test::loadDefaultConfig();
  DeviceRegistry registry;
  sim::registerSimCameras(registry);
  RigContext context;
  auto sim = registry.create<StereoCamera>({"camera", *config.atPath({"rig", "devices", "camera"}).value(), test::withRunConfig(context, config)});
  ASSERT_TRUE(sim) << sim.error().message;
  ASSERT_TRUE((*sim)->start());
  auto recorder = pipeline::Recorder::open(dir_, (*sim)->calibration());
  ASSERT_TRUE(recorder) << recorder.error().message;

  // Keep the originals: record 4 frames while holding their buffers.
  std::vector<FrameLease> originals;
  for (int i = 0; i < 4; ++i) {
    auto lease = (*sim)->acquire(1'000'000'000);
    ASSERT_TRUE(lease);
    ASSERT_TRUE(recorder->write(**lease));
    originals.push_back(std::move(*lease));
  }
  auto replay = sim::ReplayCamera::open("camera", dir_, false, false, 4);
  ASSERT_TRUE(replay) << replay.error().message;
  EXPECT_EQ((*replay)->calibration().T, (*sim)->calibration().T);
  EXPECT_EQ((*replay)->calibration().left.K, (*sim)->calibration().left.K);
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
  std::filesystem::create_directories(dir_);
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

}  // namespace
}  // namespace imp
