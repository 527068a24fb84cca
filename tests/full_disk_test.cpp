// A full disk (issue 17): a small tmpfs stands in for it. Result files are written whole
// or not at all and say the disk is full; a run that fills it ends with that error, and
// no crash. The test needs to mount a tmpfs (root, or a user namespace); it says so and
// skips where it may not.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "runtime/core/calibration_io.hpp"
#include "runtime/core/file_write.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/ibr/scene_dataset.hpp"
#include "test_config.hpp"
#include "tests/run_imp.hpp"

namespace imp {
namespace {

namespace fs = std::filesystem;

class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("imp_full_disk_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=300k") != 0) {
      fs::remove(dir_);
      GTEST_SKIP() << "cannot mount a small tmpfs here (" << std::strerror(errno) << "): not root";
    }
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount(dir_.c_str());
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // writeAtomically's temporaries are named "<file>.tmp.<pid>.<n>".
  static bool hasTemporary(const fs::path& dir) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
    return false;
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
  bool mounted_ = false;
};

TEST_F(FullDisk, AResultFileIsWrittenWholeOrNotAtAllAndSaysTheDiskIsFull) {
  const fs::path file = dir_ / "stats.json";
  ASSERT_TRUE(files::writeAtomically(file.string(), "{\"frames\": 1}\n"));
  const std::string big(1 << 20, 'x');
  auto s = files::writeAtomically(file.string(), big);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("stats.json"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("the disk is full"), std::string::npos) << s.error().message;
  EXPECT_EQ(read(file), "{\"frames\": 1}\n") << "the old file is kept whole";
  EXPECT_FALSE(hasTemporary(dir_)) << "no temporary is left behind";
}

TEST_F(FullDisk, ARunThatFillsTheDiskStopsWithThatErrorAndDoesNotCrash) {
  const auto out = dir_ / "out", rec = dir_ / "rec";
  auto r = test::runImp("run --frames 60 --pace fast --out " + out.string() + " --record " + rec.string());
  EXPECT_GE(r.exitCode, 0) << "killed by a signal:\n" << r.output;
  EXPECT_NE(r.output.find("the disk is full"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("recording stopped after"), std::string::npos) << r.output;
  // What was recorded before the disk filled is readable: the index names only whole frames.
  const std::string index = read(rec / "index.csv");
  ASSERT_FALSE(index.empty()) << r.output;
  std::istringstream lines(index);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::vector<std::string> fields;
    std::istringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    ASSERT_EQ(fields.size(), 6u) << line;
    EXPECT_TRUE(fs::exists(rec / fields[4]) && fs::exists(rec / fields[5])) << line;
  }
}

// The scene capture (issue 14) writes its files the same way: a capture that fills the
// disk says so, leaves no half image and no manifest (so it never loads as finished).
TEST_F(FullDisk, ASceneCaptureThatFillsTheDiskSaysSoAndIsNotFinished) {
  auto calibration = calibration::readStereo(test::configPath("calibration/sim-stereo.yaml"));
  ASSERT_TRUE(calibration) << calibration.error().message;
  auto proxy = ibr::ProxyMesh::load(test::configPath("scenes/haptic-desk-proxy.yaml"));
  ASSERT_TRUE(proxy) << proxy.error().message;
  const std::string scene = (dir_ / "scene").string();
  auto writer = ibr::DatasetWriter::create(scene, *calibration, *proxy, "full_disk_test");
  ASSERT_TRUE(writer) << writer.error().message;
  cv::Mat noise(calibration->left.height, calibration->left.width, CV_8UC3);  // ~1.4 MB as PNG: over 300 KiB
  cv::randu(noise, 0, 256);
  auto added = writer->add(ibr::CapturedView{}, toView(noise, PixelFormat::Bgr8));
  ASSERT_FALSE(added);
  EXPECT_NE(added.error().message.find("the disk is full"), std::string::npos) << added.error().message;
  EXPECT_NE(added.error().message.find("images/000000.png"), std::string::npos) << added.error().message;
  EXPECT_FALSE(fs::exists(scene + "/images/000000.png")) << "no half image";
  EXPECT_FALSE(hasTemporary(scene + "/images"));
  EXPECT_FALSE(fs::exists(scene + "/manifest.yaml"));
  EXPECT_FALSE(ibr::SceneDataset::load(scene)) << "an unfinished capture does not load";
}

}  // namespace
}  // namespace imp
