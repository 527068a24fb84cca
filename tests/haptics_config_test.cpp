// The haptic loop's config files: the scene (tool, real counterparts, objects), the
// calibration giving T_board_base, and the run config's `haptics:` section. Good files
// read as written; every bad one is an error naming the file, line and key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "runtime/core/yaml_loader.hpp"
#include "runtime/haptics/haptic_calibration.hpp"
#include "runtime/haptics/haptics_config.hpp"
#include "runtime/haptics/scene.hpp"

namespace imp::haptics {
namespace {

Result<Scene> sceneFrom(const std::string& yaml) {
  auto root = config::parseYaml(yaml, "scene.yaml");
  if (!root) return std::unexpected(root.error());
  return parseScene(*root);
}

const char* kTool = "tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.01}]}\n";

TEST(SceneFile, TheDemoSceneReads) {
  auto scene = loadScene(std::string(IMP_TEST_CONFIG_DIR) + "/scenes/wrench-demo.yaml");
  ASSERT_TRUE(scene) << scene.error().message;
  EXPECT_EQ(scene->tool.name, "wrench");
  EXPECT_EQ(scene->tool.shapes.size(), 4u);
  EXPECT_DOUBLE_EQ(scene->tool.massKg, 0.10);
  EXPECT_TRUE(scene->tool.meshFile.ends_with("scenes/wrench.gltf")) << scene->tool.meshFile;
  ASSERT_EQ(scene->real.size(), 2u);
  EXPECT_EQ(scene->real[0].shape.kind, ShapeKind::Plane);
  EXPECT_EQ(scene->real[1].shape.kind, ShapeKind::Box);
  EXPECT_TRUE(scene->real[1].shape.size.isApprox(Eigen::Vector3d(0.30, 0.20, 0.10)));
  ASSERT_EQ(scene->objects.size(), 3u);
  EXPECT_GT(scene->objects[0].massKg, 0);
}

TEST(SceneFile, ShapesPosesAndMaterialsAreRead) {
  auto scene = sceneFrom(std::string(kTool) + R"(
objects:
  - {name: can, shape: cylinder, radius: 0.02, length: 0.06, position: [0.1, 0.2, 0.03], rpy_deg: [90, 0, 0],
     mass_kg: 0.05, friction: 0.3, restitution: 0.5, color_rgb: [255, 0, 0]}
)");
  ASSERT_TRUE(scene) << scene.error().message;
  const BodySpec& can = scene->objects.at(0);
  EXPECT_EQ(can.shape.kind, ShapeKind::Cylinder);
  EXPECT_DOUBLE_EQ(can.shape.radius, 0.02);
  EXPECT_DOUBLE_EQ(can.shape.length, 0.06);
  EXPECT_TRUE(can.shape.pose.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.03)));
  EXPECT_TRUE((can.shape.pose.linear() * Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_DOUBLE_EQ(can.material.friction, 0.3);
  EXPECT_DOUBLE_EQ(can.material.restitution, 0.5);
  EXPECT_FLOAT_EQ(can.color.x(), 1.0f);
}

struct BadScene {
  const char* yaml;
  const char* where;  // what the message must name
};

class BadSceneFile : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadSceneFile, NamesTheKey) {
  auto scene = sceneFrom(GetParam().yaml);
  ASSERT_FALSE(scene) << GetParam().yaml;
  EXPECT_NE(scene.error().message.find(GetParam().where), std::string::npos) << scene.error().message;
  EXPECT_EQ(scene.error().message.rfind("scene.yaml:", 0), 0u) << scene.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Keys, BadSceneFile,
    ::testing::Values(
        BadScene{"tool: {mass_kg: 0, shapes: [{shape: sphere, radius: 0.01}]}", "tool.mass_kg: must be > 0"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.01}], mas: 3}", "tool.mas: unknown key 'mas'"},
        BadScene{"tool: {mass_kg: 0.1, shapes: []}", "tool.shapes: expected a list of at least one shape"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.01}, {shape: cube, size: [1, 1, 1]}]}",
                 "tool.shapes[1].shape: unknown shape 'cube'"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: -1}]}", "tool.shapes[0].radius: must be > 0"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: sphere, size: [1, 1, 1]}]}",
                 "tool.shapes[0].size: unknown key 'size'"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: box, size: [0.1, 0, 0.1]}]}", "tool.shapes[0].size: every edge"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: plane, normal: [0, 0, 1]}]}", "tool.shapes[0].shape: unknown shape 'plane'"},
        BadScene{"tool: {mass_kg: 0.1, center_of_mass: [0, 0, 0], shapes: [{shape: sphere, radius: 0.01}]}",
                 "tool.center_of_mass: give both"},
        BadScene{"tool: {mass_kg: 0.1, mesh: {file: w.gltf, scale: 2}, shapes: [{shape: sphere, radius: 0.01}]}",
                 "tool.mesh.scale: unknown key"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.01}]}\nreal: [{name: d, shape: plane, normal: [0, 0, 0]}]",
                 "real[0].normal: must not be zero"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.01}]}\nreal: [{name: d, shape: plane, normal: [0, 0, 1], position: [0, 0, 0]}]",
                 "real[0].position: unknown key"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.01}]}\nobjects: [{name: b, shape: sphere, radius: 0.01}]",
                 "objects[0]: missing required key 'mass_kg'"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.01}]}\nobjects: [{name: b, shape: sphere, radius: 0.01, mass_kg: 1, restitution: 2}]",
                 "objects[0].restitution: must be in 0..1"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.01}]}\nobjects: [{name: b, shape: sphere, radius: 0.01, mass_kg: 1}, {name: b, shape: sphere, radius: 0.01, mass_kg: 1}]",
                 "objects[1].name: 'b' is there twice"},
        BadScene{"tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.01}]}\ngravity: [0, 0]", "gravity"},
        BadScene{"tools: {}", "tools: unknown key 'tools'"},
        BadScene{"gravity: [0, 0, -9.81]", "missing required key 'tool'"}),
    // Case numbers as names: ctest then lists Keys/BadSceneFile.NamesTheKey/3, not the bytes of the struct.
    [](const ::testing::TestParamInfo<BadScene>& info) { return "case" + std::to_string(info.index); });

Result<HapticCalibration> calibrationFrom(const std::string& yaml) {
  auto root = config::parseYaml(yaml, "calibration.yaml");
  if (!root) return std::unexpected(root.error());
  return parseHapticCalibration(*root);
}

TEST(HapticCalibrationFile, ThePoseFormAndTheMatrixFormAgree) {
  auto pose = calibrationFrom("T_board_base: {position: [0.4, 0.06, 0.0], rpy_deg: [0, 0, -90]}\nmethod: manual");
  ASSERT_TRUE(pose) << pose.error().message;
  auto matrix = calibrationFrom(
      "T_board_base: {matrix: [[0, 1, 0, 0.4], [-1, 0, 0, 0.06], [0, 0, 1, 0], [0, 0, 0, 1]]}\nrms_mm: 0.7\npoints: 12");
  ASSERT_TRUE(matrix) << matrix.error().message;
  EXPECT_TRUE(pose->T_board_base.isApprox(matrix->T_board_base, 1e-12));
  EXPECT_EQ(matrix->rmsMm, 0.7);
  EXPECT_EQ(matrix->points, 12);
  // The base's -y (the arm's reach) is the board's -x.
  EXPECT_TRUE((pose->T_board_base.linear() * Eigen::Vector3d(0, -1, 0)).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
}

TEST(HapticCalibrationFile, WhatIsWrittenReadsBack) {
  HapticCalibration c;
  c.T_board_base = Eigen::Translation3d(0.1, -0.2, 0.03) * Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  c.method = "rigid";
  c.rmsMm = 0.4;
  c.points = 9;
  auto back = calibrationFrom(formatHapticCalibration(c));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_TRUE(back->T_board_base.isApprox(c.T_board_base, 1e-6));
  EXPECT_EQ(back->method, "rigid");
  EXPECT_NEAR(*back->rmsMm, 0.4, 1e-9);
  EXPECT_EQ(back->points, 9);
}

TEST(HapticCalibrationFile, BadFilesNameTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"method: manual", "missing required key 'T_board_base'"},
      {"T_board_base: {position: [0, 0, 0], rpy: [0, 0, 0]}", "T_board_base.rpy: unknown key"},
      {"T_board_base: {matrix: [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}", "T_board_base.matrix: the 3x3 part is not a rotation"},
      {"T_board_base: {matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]}", "T_board_base.matrix: expected 4 rows"},
      {"T_board_base: {matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]}", "the last row must be [0, 0, 0, 1]"},
      {"T_board_base: {position: [0, 0, 0]}\nrms_mm: -1", "rms_mm: must be >= 0"},
      {"T_board_base: {position: [0, 0, 0]}\nresidual: 1", "residual: unknown key"},
  };
  for (const auto& [yaml, where] : cases) {
    auto c = calibrationFrom(yaml);
    ASSERT_FALSE(c) << yaml;
    EXPECT_NE(c.error().message.find(where), std::string::npos) << c.error().message;
    EXPECT_EQ(c.error().message.rfind("calibration.yaml:", 0), 0u) << c.error().message;
  }
}

// The `haptics:` section, with scene and calibration files beside it.
class HapticsSection : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per process: ctest runs this fixture's tests side by side.
    dir_ = std::filesystem::path(::testing::TempDir()) / ("haptics_section_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    write("scene.yaml", kTool);
    write("calibration.yaml", "T_board_base: {position: [0.4, 0.06, 0], rpy_deg: [0, 0, -90]}\n");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  Result<HapticsConfig> parse(const std::string& body) {
    write("run.yaml", "haptics:\n" + body);
    auto root = config::loadYaml((dir_ / "run.yaml").string());
    if (!root) return std::unexpected(root.error());
    return parseHapticsConfig(*root->find("haptics"));
  }
  std::filesystem::path dir_;
};

TEST_F(HapticsSection, ReadsItsFilesAndSettings) {
  auto c = parse(R"(  scene: scene.yaml
  calibration: calibration.yaml
  servo_hz: 2000
  physics_hz: 800
  coupling: {stiffness_n_per_m: 400, damping_ns_per_m: 2, orientation: {frequency_hz: 10, damping_ratio: 1}}
  ramp_s: 0.25
  watchdog: {servo_stall_ms: 0.4, physics_stall_ms: 1.5}
  realtime: {enabled: false, priority: 60, lock_memory: false}
  history_s: 30
)");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->servoHz, 2000);
  EXPECT_EQ(c->physicsHz, 800);
  EXPECT_EQ(c->coupling.stiffnessNPerM, 400);
  EXPECT_EQ(c->coupling.dampingNsPerM, 2);
  EXPECT_EQ(c->coupling.orientationHz, 10);
  EXPECT_EQ(c->coupling.orientationDampingRatio, 1);
  EXPECT_EQ(c->rampS, 0.25);
  EXPECT_EQ(c->watchdog.servoStallMs, 0.4);
  EXPECT_EQ(c->watchdog.physicsStallMs, 1.5);
  EXPECT_FALSE(c->realtime.enabled);
  EXPECT_EQ(c->realtime.priority, 60);
  EXPECT_EQ(c->historyS, 30);
  EXPECT_TRUE(c->calibration.T_board_base.translation().isApprox(Eigen::Vector3d(0.4, 0.06, 0)));
  EXPECT_EQ(c->scene.tool.shapes.size(), 1u);
}

TEST_F(HapticsSection, BadSettingsNameTheKey) {
  const std::pair<std::string, std::string> cases[] = {
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  servo_hz: 200\n", "haptics.servo_hz: must be within [500, 10000] Hz"},
      // Issue 30: these asked the loop for gigabytes of history (bad_alloc).
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  servo_hz: 1e9\n", "haptics.servo_hz: must be within [500, 10000] Hz"},
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  servo_hz: 1e7\n", "haptics.servo_hz: must be within [500, 10000] Hz"},
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  coupling: {stifness_n_per_m: 1}\n", "haptics.coupling.stifness_n_per_m: unknown key"},
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  coupling: {stiffness_n_per_m: 0}\n", "haptics.coupling.stiffness_n_per_m: must be > 0"},
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  realtime: {priority: 99}\n", "haptics.realtime.priority: must be in 11..94"},
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  watchdog: {servo_stall_ms: 0}\n", "haptics.watchdog.servo_stall_ms: must be > 0"},
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  physics: 1\n", "haptics.physics: unknown key"},
      // Issue 30, hostile pass 4, case 24: these were taken, so the watchdog never fired and the
      // forces never came in.
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  watchdog: {servo_stall_ms: 1e300}\n", "haptics.watchdog.servo_stall_ms: must be <= 100"},
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  watchdog: {physics_stall_ms: 1e300}\n", "haptics.watchdog.physics_stall_ms: must be <= 100"},
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  ramp_s: 1e300\n", "haptics.ramp_s: must be <= 10"},
      {"  scene: scene.yaml\n  calibration: calibration.yaml\n  coupling: {orientation: {damping_ratio: 1e308}}\n", "haptics.coupling.orientation.damping_ratio: must be <= 2"},
      {"  calibration: calibration.yaml\n", "haptics: missing required key 'scene'"},
      {"  scene: absent.yaml\n  calibration: calibration.yaml\n", "haptics.scene: "},
  };
  for (const auto& [body, where] : cases) {
    auto c = parse(body);
    ASSERT_FALSE(c) << body;
    EXPECT_NE(c.error().message.find(where), std::string::npos) << c.error().message;
    EXPECT_NE(c.error().message.find("run.yaml:"), std::string::npos) << c.error().message;
  }
}

TEST_F(HapticsSection, AnErrorInsideTheSceneFileNamesBothFiles) {
  write("scene.yaml", "tool: {mass_kg: 0.1, shapes: [{shape: sphere, radius: 0.01, colour: red}]}\n");
  auto c = parse("  scene: scene.yaml\n  calibration: calibration.yaml\n");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("run.yaml:2: haptics.scene: "), std::string::npos) << c.error().message;
  EXPECT_NE(c.error().message.find("scene.yaml:1: tool.shapes[0].colour: unknown key 'colour'"), std::string::npos)
      << c.error().message;
}

}  // namespace
}  // namespace imp::haptics
