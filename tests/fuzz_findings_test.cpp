// What the fuzz harnesses (tests/fuzz/) found, each as a plain unit test beside the input
// kept in the harness's corpus: bad input gives an error naming the file, never a throw,
// an unbounded allocation or undefined behaviour.
#include <gtest/gtest.h>

#include <fstream>

#include "runtime/core/calibration_io.hpp"

namespace imp {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

void expectCalibrationError(const std::string& name, const std::string& text, const std::string& what) {
  const std::string path = writeTemp(name, text);
  auto calib = calibration::readStereoOrMono(path, nullptr);
  ASSERT_FALSE(calib) << name;
  EXPECT_NE(calib.error().message.find(path), std::string::npos) << calib.error().message;
  EXPECT_NE(calib.error().message.find(what), std::string::npos) << calib.error().message;
}

TEST(FuzzFindings, ACalibrationFileThatIsNotAMapIsAnError) {
  expectCalibrationError("list.yaml", "%YAML:1.0\n- image_width\n- 640\n", "expected a map of keys");
}

TEST(FuzzFindings, ACalibrationMatrixIsCheckedBeforeOpenCvSizesIt) {
  const std::string head = "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n";
  // `cols:_` is no `cols`: OpenCV would have asked for 80 GB.
  expectCalibrationError("cols.yaml", head + "   rows: 5\n   cols:_ 1\n   dt: d\n   data: [ 1., 2. ]\n",
                         "camera_matrix: not an OpenCV matrix");
  expectCalibrationError("rows.yaml", head + "   rows: 300000\n   cols: 300000\n   dt: d\n   data: [ 1. ]\n",
                         "camera_matrix: expected 9 values");
  expectCalibrationError("dt.yaml", head + "   rows: 3\n   cols: 3\n   dt: 9000000d\n   data: [ 1., 2., 3., 4., 5., 6., 7., 8., 9. ]\n",
                         "dt '9000000d'");
}

}  // namespace
}  // namespace imp
