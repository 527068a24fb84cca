// The scene capture dataset on disk: what the writer stores reads back exactly, and a
// dataset with a missing or corrupt file is an error that names the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "runtime/core/calibration_io.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/ibr/scene_dataset.hpp"
#include "test_config.hpp"

namespace imp::ibr {
namespace {

namespace fs = std::filesystem;

class SceneDatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto calibration = calibration::readStereo(test::configPath("calibration/sim-stereo.yaml"));
    ASSERT_TRUE(calibration) << calibration.error().message;
    calibration_ = *calibration;
    auto proxy = ProxyMesh::load(test::configPath("scenes/haptic-desk-proxy.yaml"));
    ASSERT_TRUE(proxy) << proxy.error().message;
    proxy_ = *proxy;
    dir_ = (fs::path(::testing::TempDir()) / ("imp_dataset_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    write(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write(const std::string& dir) {
    auto writer = DatasetWriter::create(dir, calibration_, proxy_, "test");
    ASSERT_TRUE(writer) << writer.error().message;
    for (int i = 0; i < 3; ++i) {
      cv::Mat image(600, 800, CV_8UC3, cv::Scalar(40 * i, 90, 200 - 30 * i));
      cv::circle(image, {100 + 200 * i, 300}, 50, cv::Scalar(255, 255, 255), cv::FILLED);
      images_.push_back(image);
      CapturedView view;
      view.eye = i == 2 ? 1 : 0;
      view.timestamp = 1'000'000'000LL + i * 33'333'333LL;
      view.tracking = "stereo";
      view.rmsPx = 0.25 * i;
      view.T_cam_board = Eigen::Translation3d(0.01 * i, -0.02, 0.5) * Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitY());
      poses_.push_back(view.T_cam_board);
      ASSERT_TRUE(writer->add(view, toView(image, PixelFormat::Bgr8)));
    }
    ASSERT_TRUE(writer->finish());
  }

  // A copy of the dataset with `edit` applied, loaded; the error message.
  template <class Edit>
  std::string errorAfter(Edit edit) {
    const std::string copy = dir_ + "_copy";
    fs::remove_all(copy);
    fs::copy(dir_, copy, fs::copy_options::recursive);
    edit(copy);
    auto ds = SceneDataset::load(copy);
    fs::remove_all(copy);
    EXPECT_FALSE(ds.has_value());
    return ds ? std::string() : ds.error().message;
  }

  static void replaceLine(const std::string& path, int lineNo, const std::string& text) {
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    lines.at(static_cast<std::size_t>(lineNo - 1)) = text;
    std::ofstream out(path, std::ios::trunc);
    for (const std::string& l : lines) out << l << "\n";
  }

  StereoCalibration calibration_;
  ProxyMesh proxy_;
  std::string dir_;
  std::vector<cv::Mat> images_;
  std::vector<Eigen::Isometry3d> poses_;
};

TEST_F(SceneDatasetTest, WhatIsWrittenReadsBackExactly) {
  auto ds = SceneDataset::load(dir_);
  ASSERT_TRUE(ds) << ds.error().message;
  ASSERT_EQ(ds->views.size(), 3u);
  EXPECT_EQ(ds->source, "test");
  EXPECT_EQ(ds->proxy.vertices.size(), proxy_.vertices.size());
  EXPECT_EQ(ds->proxy.triangles, proxy_.triangles);
  EXPECT_EQ(ds->calibration.left.width, 800);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(ds->views[i].eye, i == 2 ? 1 : 0);
    EXPECT_EQ(ds->views[i].timestamp, 1'000'000'000LL + static_cast<long long>(i) * 33'333'333LL);
    EXPECT_NEAR(ds->views[i].rmsPx, 0.25 * i, 1e-9);
    EXPECT_TRUE(ds->views[i].T_cam_board.isApprox(poses_[i], 1e-9));
    auto image = ds->image(i);
    ASSERT_TRUE(image) << image.error().message;
    EXPECT_EQ(cv::norm(*image, images_[i], cv::NORM_INF), 0.0);  // lossless
  }
}

TEST_F(SceneDatasetTest, AFinishedDatasetIsNotOverwritten) {
  auto again = DatasetWriter::create(dir_, calibration_, proxy_, "test");
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("already holds a scene capture"), std::string::npos) << again.error().message;
}

TEST_F(SceneDatasetTest, MissingFilesAreNamed) {
  auto noManifest = errorAfter([](const std::string& d) { fs::remove(d + "/manifest.yaml"); });
  EXPECT_NE(noManifest.find("manifest.yaml: missing"), std::string::npos) << noManifest;
  auto noPoses = errorAfter([](const std::string& d) { fs::remove(d + "/poses.csv"); });
  EXPECT_NE(noPoses.find("poses.csv: missing"), std::string::npos) << noPoses;
  auto noProxy = errorAfter([](const std::string& d) { fs::remove(d + "/proxy.yaml"); });
  EXPECT_NE(noProxy.find("proxy.yaml"), std::string::npos) << noProxy;
  auto noCalibration = errorAfter([](const std::string& d) { fs::remove(d + "/calibration.yaml"); });
  EXPECT_NE(noCalibration.find("calibration.yaml"), std::string::npos) << noCalibration;
  auto noImage = errorAfter([](const std::string& d) { fs::remove(d + "/images/000001.png"); });
  EXPECT_NE(noImage.find("images/000001.png: missing (listed in"), std::string::npos) << noImage;
  EXPECT_NE(noImage.find("poses.csv line 3"), std::string::npos) << noImage;
}

TEST_F(SceneDatasetTest, CorruptFilesAreNamed) {
  auto garbage = errorAfter([](const std::string& d) { std::ofstream(d + "/images/000002.png") << "not an image"; });
  EXPECT_NE(garbage.find("images/000002.png: not a PNG"), std::string::npos) << garbage;
  auto wrongSize = errorAfter([](const std::string& d) {
    cv::imwrite(d + "/images/000000.png", cv::Mat(300, 400, CV_8UC3, cv::Scalar(1, 2, 3)));
  });
  EXPECT_NE(wrongSize.find("images/000000.png: 400x300"), std::string::npos) << wrongSize;
  auto badRow = errorAfter([](const std::string& d) { replaceLine(d + "/poses.csv", 3, "1,images/000001.png,left,12"); });
  EXPECT_NE(badRow.find("poses.csv:3: expected 13 fields"), std::string::npos) << badRow;
  auto badNumber = errorAfter([](const std::string& d) {
    replaceLine(d + "/poses.csv", 2, "0,images/000000.png,left,1000000000,stereo,0.0,x,0,0.5,1,0,0,0");
  });
  EXPECT_NE(badNumber.find("poses.csv:2: "), std::string::npos) << badNumber;
  auto notRotation = errorAfter([](const std::string& d) {
    replaceLine(d + "/poses.csv", 2, "0,images/000000.png,left,1000000000,stereo,0.0,0,0,0.5,2,0,0,0");
  });
  EXPECT_NE(notRotation.find("poses.csv:2: the rotation"), std::string::npos) << notRotation;
  auto count = errorAfter([](const std::string& d) { replaceLine(d + "/manifest.yaml", 4, "images: 5"); });
  EXPECT_NE(count.find("3 poses, but"), std::string::npos) << count;
  auto format = errorAfter([](const std::string& d) { replaceLine(d + "/manifest.yaml", 2, "format: something-else"); });
  EXPECT_NE(format.find("manifest.yaml:2: format"), std::string::npos) << format;
  auto yaml = errorAfter([](const std::string& d) { std::ofstream(d + "/manifest.yaml") << "format: [unclosed"; });
  EXPECT_NE(yaml.find("manifest.yaml"), std::string::npos) << yaml;
}

TEST_F(SceneDatasetTest, APngThatDoesNotDecodeIsNamedWhenItIsRead) {
  // The header is intact, the data is cut off: load() checks headers, image() decodes.
  const std::string path = dir_ + "/images/000001.png";
  const auto size = fs::file_size(path);
  fs::resize_file(path, size / 4);
  auto ds = SceneDataset::load(dir_);
  ASSERT_TRUE(ds) << ds.error().message;
  auto image = ds->image(1);
  ASSERT_FALSE(image);
  EXPECT_NE(image.error().message.find("images/000001.png: the PNG does not decode"), std::string::npos)
      << image.error().message;
}

}  // namespace
}  // namespace imp::ibr
