// The compositor's CPU-side parts: glTF bodies, the LCD layout and the mapping from the
// model's state to LCD cells, LEDs and the knob.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/render/gltf_mesh.hpp"
#include "runtime/render/lcd_atlas.hpp"
#include "runtime/render/output_state.hpp"

namespace imp::render {
namespace {

const char* kTriangle =
    R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "translation": [0, 0, 0.05]}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}], "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}}], "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAzczMPQAAAAAAAAAAAAAAAM3MzD0AAAAAAAABAAIAAAA="}], "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}], "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [0.1, 0.1, 0]}, {"bufferView": 1, "componentType": 5123, "count": COUNT, "type": "SCALAR"}]})";

std::string writeGltf(const std::string& name, const std::string& count) {
  std::string text = kTriangle;
  text.replace(text.find("COUNT"), 5, count);
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(GltfMesh, ReadsTrianglesWithTheirNodeTransformAndBaseColour) {
  auto mesh = loadGltfMesh(writeGltf("triangle.gltf", "3"));
  ASSERT_TRUE(mesh) << mesh.error().message;
  ASSERT_EQ(mesh->indices.size(), 3u);
  const Vertex& b = mesh->vertices[mesh->indices[1]];
  EXPECT_FLOAT_EQ(b.pos[0], 0.1f);
  EXPECT_FLOAT_EQ(b.pos[2], 0.05f) << "the node's translation is applied";
  EXPECT_FLOAT_EQ(b.color[0], 1.0f);
  EXPECT_FLOAT_EQ(b.color[1], 0.0f);
  EXPECT_FLOAT_EQ(std::abs(b.normal[2]), 1.0f);
}

TEST(GltfMesh, BadFilesNameTheFileAndWhatIsWrong) {
  auto missing = loadGltfMesh("/nonexistent/body.gltf");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/body.gltf"), std::string::npos);
  auto pastEnd = loadGltfMesh(writeGltf("past_end.gltf", "9"));
  ASSERT_FALSE(pastEnd);
  EXPECT_NE(pastEnd.error().message.find("accessor 1"), std::string::npos) << pastEnd.error().message;
  const std::string garbage = ::testing::TempDir() + "garbage.gltf";
  std::ofstream(garbage) << "{ not json";
  auto bad = loadGltfMesh(garbage);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("garbage.gltf"), std::string::npos);
}

product::Outputs mixerOutputs() {
  product::Outputs o;
  o.hasLcd = true;
  o.lcd.size = {0.09, 0.032};
  o.lcdDigits = {"md", "mu", "sd", "su"};
  o.lcdColon = "colon";
  o.lcdIcons = {"icon_timer", "icon_weigh"};
  o.leds = {{"led[1]", {}, {}}, {"led[2]", {}, {}}, {"led[3]", {}, {}}};
  o.orientedKnob = "speed";
  o.knobState = "OR";
  return o;
}

TEST(OutputState, TheLcdHasDigitsAroundTheColonAboveItsIcons) {
  const auto layout = lcdLayout(mixerOutputs());
  ASSERT_EQ(layout.size(), 7u);
  EXPECT_EQ(layout[2].kind, LcdPatch::Kind::Colon);
  EXPECT_EQ(layout[1].state, "mu");
  EXPECT_EQ(layout[3].state, "sd");
  for (std::size_t i = 0; i + 1 < 5; ++i) EXPECT_LE(layout[i].x1, layout[i + 1].x0 + 1e-12) << "left to right, no overlap";
  EXPECT_GT(layout[5].y0, layout[0].y1) << "icons below the digits";
}

TEST(OutputState, MapsTheModelsStateToCellsLedsAndTheKnob) {
  const std::vector<std::string> names{"md", "mu", "colon", "sd", "su", "icon_timer", "led[1]", "led[2]", "OR"};
  OutputMapper mapper(mixerOutputs(), names);
  ASSERT_EQ(mapper.missing().size(), 2u) << "icon_weigh and led[3] are not published";
  behavior::StateSnapshot s;
  s.step = 5;
  s.values = {-1, 2, 1, 3, 0, 1, 1, 2, 90};
  OutputState out;
  mapper.map(s, 0.1, out);
  EXPECT_TRUE(out.known);
  EXPECT_EQ(out.lcdCells, (std::vector<int>{LcdAtlas::kBlank, 2, LcdAtlas::kColon, 3, 0, LcdAtlas::kIconTimer, LcdAtlas::kBlank}));
  EXPECT_EQ(out.ledsLit, (std::vector<bool>{true, true, false}));
  mapper.map(s, 0.3, out);
  EXPECT_EQ(out.ledsLit, (std::vector<bool>{true, false, false})) << "a flashing LED is off in the second quarter second";
  EXPECT_NEAR(out.knobAngleRad, M_PI / 2, 1e-12);
  mapper.map(behavior::StateSnapshot{}, 0, out);
  EXPECT_FALSE(out.known) << "no model step yet: everything off";
}

}  // namespace
}  // namespace imp::render
