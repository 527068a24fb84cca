// The product model of runtime/core: the prototype and the board parsed once, bad
// input named by file and key, and the one ray-control hit test on hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/core/product/control_hit.hpp"
#include "runtime/core/product/product_model.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "test_config.hpp"

namespace imp::product {
namespace {

Prototype hotMixer() {
  const ParamNode config = test::loadDefaultConfig();
  auto model = Prototype::parse(**config.at("prototype"));
  EXPECT_TRUE(model) << (model ? "" : model.error().message);
  return model ? *model : Prototype{};
}

std::string parseError(const std::string& yaml) {
  auto node = config::parseYaml(yaml, "proto.yaml");
  EXPECT_TRUE(node);
  auto m = Prototype::parse(*node);
  EXPECT_FALSE(m);
  return m ? std::string() : m.error().message;
}

TEST(Prototype, ParsesTheHotMixer) {
  const Prototype m = hotMixer();
  EXPECT_EQ(m.name, "hot-mixer");
  ASSERT_EQ(m.controls.size(), 16u);
  const Control* power = m.find("power");
  ASSERT_NE(power, nullptr);
  EXPECT_EQ(power->shape, Control::Shape::Circle);
  EXPECT_EQ(power->kind, Control::Kind::Button);
  EXPECT_TRUE(power->center.isApprox(Eigen::Vector3d(-0.115, -0.070, 0)));
  const Control* knob = m.firstKnob();
  ASSERT_NE(knob, nullptr);
  EXPECT_EQ(knob->id, "speed");
  EXPECT_EQ(knob->countsPerDetent, 4);
  EXPECT_NEAR(knob->angleMaxRad, 300 * M_PI / 180, 1e-12);
  EXPECT_FALSE(knob->endless);
  EXPECT_TRUE(m.outputs.hasLcd);
  EXPECT_EQ(m.outputs.lcdDigits, (std::vector<std::string>{"md", "mu", "sd", "su"}));
  EXPECT_EQ(m.outputs.leds.size(), 8u);
  EXPECT_EQ(m.outputs.leds[0].id, "led[1]");
  EXPECT_EQ(m.outputs.orientedKnob, "speed");
  EXPECT_TRUE(m.T_board_prototype.translation().isApprox(Eigen::Vector3d(0, 0.06, 0.10)));
  EXPECT_TRUE(m.bodySize.isApprox(Eigen::Vector3d(0.30, 0.20, 0.10)));
  ASSERT_TRUE(m.behavior.has_value());
  EXPECT_EQ(m.behavior->kind, "fmu");
  EXPECT_EQ(m.behavior->events.size(), 16u);
}

TEST(Prototype, BadInputNamesFileAndKey) {
  EXPECT_NE(parseError("controls:\n  buttons:\n    - {id: a, center: [0, 0], size: [0.01, 0.01]}\n").find("proto.yaml:3"),
            std::string::npos);
  EXPECT_NE(parseError("controls:\n  buttons:\n    - {id: a, center: [0, 0, 0], size: [0.01, 0.01], shape: hex}\n")
                .find("shape"),
            std::string::npos);
  EXPECT_NE(parseError("controls:\n  buttons:\n    - {id: a, center: [0, 0, 0], size: [0.01, 0.01]}\n"
                       "    - {id: a, center: [0, 0, 0], size: [0.01, 0.01]}\n")
                .find("used twice"),
            std::string::npos);
  EXPECT_NE(parseError("controls:\n  knobs:\n    - {id: k, center: [0, 0, 0], radius: 0.01, angle_range_deg: [10, 5]}\n")
                .find("max > min"),
            std::string::npos);
  EXPECT_NE(parseError("controls:\n  buttons:\n    - {id: a, center: [0, 0, 0], size: [0.01, 0.01], colour: red}\n")
                .find("colour"),
            std::string::npos);
  EXPECT_NE(parseError("outputs:\n  knob_orientation: {knob: nope, state: OR}\n").find("nope"), std::string::npos);
  // A typo at the top of the file is an error too, not a section silently left out.
  EXPECT_NE(parseError("name: x\ncontrol: {buttons: []}\n").find("proto.yaml:2: control: unknown key"), std::string::npos)
      << parseError("name: x\ncontrol: {buttons: []}\n");
  EXPECT_NE(parseError("body: {size: [0.1, 0, 0.1]}\n").find("body.size: every side must be > 0"), std::string::npos);
}

TEST(ProductModel, TheBoardIsTheDeskJoinedByThePrototypesTags) {
  auto product = ProductModel::parse(test::loadDefaultConfig());
  ASSERT_TRUE(product) << product.error().message;
  ASSERT_TRUE(product->board && product->prototype);
  ASSERT_EQ(product->board->tags().size(), 6u);  // four on the desk, two on the panel
  const BoardTag* desk = product->board->find(0);
  const BoardTag* panel = product->board->find(10);
  ASSERT_NE(desk, nullptr);
  ASSERT_NE(panel, nullptr);
  EXPECT_FALSE(desk->onPrototype);
  EXPECT_TRUE(panel->onPrototype);
  // Tag 10 sits at [-0.12, 0.07, 0] on the panel; the panel at [0, 0.06, 0.10] on the desk.
  EXPECT_TRUE(panel->T_board_tag.translation().isApprox(Eigen::Vector3d(-0.12, 0.13, 0.10), 1e-12));
  // Corner 0 is the tag's bottom-left: half its 40 mm edge to the left and down.
  EXPECT_TRUE(panel->corners[0].isApprox(Eigen::Vector3d(-0.14, 0.11, 0.10), 1e-12));
}

TEST(ProductModel, APrototypeAloneIsTrackedByItsOwnTags) {
  const ParamNode config = test::loadDefaultConfig();
  ParamNode noBoard = ParamNode::map(config.file(), 1, "");
  for (const auto& [k, v] : config.members())
    if (k != "board") noBoard.add(k, v);
  auto product = ProductModel::parse(noBoard);
  ASSERT_TRUE(product) << product.error().message;
  ASSERT_TRUE(product->board);
  EXPECT_EQ(product->board->tags().size(), 2u);
  EXPECT_TRUE(product->board->find(11)->onPrototype);
}

TEST(ProductModel, TagIdsAreUniqueAcrossDeskAndPrototype) {
  auto config = config::parseYaml(
      "board: {tags: [{id: 10, size: 0.05, position: [0, 0, 0]}]}\n"
      "prototype:\n  pose_on_board: {position: [0, 0, 0]}\n  tags: [{id: 10, size: 0.04, position: [0, 0, 0]}]\n",
      "run.yaml");
  ASSERT_TRUE(config);
  auto product = ProductModel::parse(*config);
  ASSERT_FALSE(product);
  EXPECT_NE(product.error().message.find("run.yaml:4: prototype.tags[0].id: tag id 10 is used twice"), std::string::npos)
      << product.error().message;
}

// Two buttons on the panel z = 0 and one on a raised face z = 0.02, facing +z.
std::vector<Control> panel() {
  Control a;
  a.id = "a";
  a.center = {0, 0, 0};
  a.size = {0.02, 0.01};  // 20 x 10 mm
  Control b = a;
  b.id = "b";
  b.center = {0.05, 0, 0};
  b.shape = Control::Shape::Circle;
  b.size = {0.02, 0.02};  // 20 mm across
  Control raised = a;
  raised.id = "raised";
  raised.center = {0.05, 0.05, 0.02};
  return {a, b, raised};
}

TEST(ControlHit, StraightDownOntoACentre) {
  const auto controls = panel();
  const ControlHit hit = hitControl(controls, {0, 0, 0.3}, {0, 0, -1});
  ASSERT_NE(hit.control, nullptr);
  EXPECT_EQ(hit.control->id, "a");
  EXPECT_NEAR(hit.distanceM, 0.3, 1e-12);
  EXPECT_TRUE(hit.pointPrototype.isApprox(Eigen::Vector3d(0, 0, 0), 1e-12));
}

TEST(ControlHit, ObliqueRayLandsWhereTheLineMeetsThePlane) {
  const auto controls = panel();
  // From (0.05, -0.1, 0.1) towards (0, 1, -1)/sqrt2 direction scaled: it meets z = 0 at y = 0.
  const ControlHit hit = hitControl(controls, {0.05, -0.1, 0.1}, {0, 1, -1});
  ASSERT_NE(hit.control, nullptr);
  EXPECT_EQ(hit.control->id, "b");
  EXPECT_NEAR(hit.distanceM, 0.1, 1e-12);  // in units of the (non-unit) direction
  EXPECT_TRUE(hit.pointPrototype.isApprox(Eigen::Vector3d(0.05, 0, 0), 1e-12));
}

TEST(ControlHit, EdgesCountAsInsideJustBeyondDoNot) {
  const auto controls = panel();
  EXPECT_EQ(hitControl(controls, {0.01, 0.005, 1}, {0, 0, -1}).control->id, "a");       // the rectangle's corner
  EXPECT_EQ(hitControl(controls, {0.0101, 0.0, 1}, {0, 0, -1}).control, nullptr);        // 0.1 mm right of it
  EXPECT_EQ(hitControl(controls, {0.05 + 0.01 * std::sqrt(0.5) - 1e-9, 0.01 * std::sqrt(0.5) - 1e-9, 1}, {0, 0, -1})
                .control->id,
            "b");  // on the circle's rim at 45 degrees
  EXPECT_EQ(hitControl(controls, {0.0575, 0.0075, 1}, {0, 0, -1}).control, nullptr);  // inside b's square, outside its circle
}

TEST(ControlHit, TheNearestHitWinsAndNothingBehindTheOrigin) {
  const auto controls = panel();
  // Straight down through the raised button: it is met first (0.28 m), before the panel.
  const ControlHit hit = hitControl(controls, {0.05, 0.05, 0.3}, {0, 0, -1});
  ASSERT_NE(hit.control, nullptr);
  EXPECT_EQ(hit.control->id, "raised");
  EXPECT_NEAR(hit.distanceM, 0.28, 1e-12);
  EXPECT_EQ(hitControl(controls, {0, 0, 0.3}, {0, 0, 1}).control, nullptr);  // pointing away
  EXPECT_EQ(hitControl(controls, {0, 0, 0.3}, {1, 0, 0}).control, nullptr);  // parallel to the panel
  EXPECT_EQ(hitControl(controls, {0, 0, 0.3}, {0, 0, 1}).distanceM, 0.0);
}

}  // namespace
}  // namespace imp::product
