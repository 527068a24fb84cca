// What the fuzz harnesses (tests/fuzz/) found, each as a plain unit test beside the input
// kept in the harness's corpus: bad input gives an error naming the file, never a throw,
// an unbounded allocation or undefined behaviour.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>

#include "runtime/behavior/raw_codec.hpp"
#include "runtime/core/calibration_io.hpp"
#include "runtime/render/gltf_mesh.hpp"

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
  // `cols:_` is no `cols`: OpenCV would have asked for 80 GB. yaml-cpp, which reads the text
  // first, finds no value for it.
  expectCalibrationError("cols.yaml", head + "   rows: 5\n   cols:_ 1\n   dt: d\n   data: [ 1., 2. ]\n",
                         "cols.yaml:8: not OpenCV FileStorage YAML");
  expectCalibrationError("rows.yaml", head + "   rows: 300000\n   cols: 300000\n   dt: d\n   data: [ 1. ]\n",
                         "camera_matrix: expected 9 values");
  expectCalibrationError("dt.yaml", head + "   rows: 3\n   cols: 3\n   dt: \"9000000d\"\n   data: [ 1., 2., 3., 4., 5., 6., 7., 8., 9. ]\n",
                         "dt '9000000d'");
}

// OpenCV's YAML parser loops forever on this (36 bytes, fuzz.calibration): it is refused
// before OpenCV sees it, naming the line of the indented first key.
TEST(FuzzFindings, ACalibrationOpenCvWouldHangOnIsRefusedFirst) {
  expectCalibrationError("hang.yaml", "%YAML:1.%rix\n   rows: 3\n  : \n-ortior", "not OpenCV FileStorage YAML");
  expectCalibrationError("hang2.yaml", "%YAML:1.0\n   rows: 3\n  x: \n-ortior", "hang2.yaml:2");
}

// And on this (162 bytes, fuzz.calibration in a CI run): documents after documents with list
// items and indented keys between them. yaml-cpp reads it first; OpenCV never sees it.
TEST(FuzzFindings, ACalibrationOfSeveralDocumentsIsRefusedBeforeOpenCvSeesIt) {
  std::ifstream in(std::string(IMP_TEST_CONFIG_DIR) + "/../tests/fuzz/corpus/calibration/hang-opencv-yaml-documents.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GT(text.size(), 100u);
  expectCalibrationError("documents.yaml", text, "not OpenCV FileStorage YAML");
  expectCalibrationError("two.yaml", "%YAML:1.0\n---\nimage_width: 640\n---\nimage_width: 640\n", "several YAML documents");
  // yaml-cpp's own LoadAll never returns on this one (5 bytes, fuzz.calibration): the documents are counted to two.
  expectCalibrationError("endless.yaml", ",L:M!", "not OpenCV FileStorage YAML");
}

TEST(FuzzFindings, AnEventSequenceFromThePeerIsClampedNotCast) {
  EXPECT_EQ(behavior::echoedSequence(12.0), 12u);
  EXPECT_EQ(behavior::echoedSequence(12.9), 12u);
  EXPECT_EQ(behavior::echoedSequence(-5.0), 0u);
  EXPECT_EQ(behavior::echoedSequence(std::nan("")), 0u);
  EXPECT_EQ(behavior::echoedSequence(1e300), std::numeric_limits<std::uint64_t>::max());
}

TEST(FuzzFindings, GltfIndicesAtAnOddOffsetAreRead) {
  // The test triangle with one byte between positions and indices: the uint16 indices sit at 37.
  const std::string gltf =
      R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}], )"
      R"("meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}], )"
      R"("buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAzczMPQAAAAAAAAAAAAAAAM3MzD0AAAAAAAAAAQACAAA="}], )"
      R"("bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 37, "byteLength": 6}], )"
      R"("accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [0.1, 0.1, 0]}, )"
      R"({"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})";
  auto mesh = render::loadGltfMesh(writeTemp("odd.gltf", gltf));
  ASSERT_TRUE(mesh) << mesh.error().message;
  ASSERT_EQ(mesh->indices.size(), 3u);
  EXPECT_FLOAT_EQ(mesh->vertices[mesh->indices[1]].pos[0], 0.1f);
}

}  // namespace
}  // namespace imp
