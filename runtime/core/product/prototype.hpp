#pragma once
// The product's interface as the prototype file declares it, in the prototype frame
// (metres): where the rapid prototype stands on the desk, its body, the controls the
// fingertip ray can enable (buttons, knobs with their encoder mapping), the output
// elements the compositor draws (LCD, LEDs, knob orientation) and the behaviour
// section. Plain data, parsed once (product_model.hpp): interaction, render, the
// simulator and the behaviour setup all read this one copy.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hal/param_tree.hpp"
#include "runtime/core/behavior_config.hpp"

namespace imp::product {

struct Control {
  enum class Kind { Button, Knob };
  enum class Shape { Rect, Circle };
  std::string id;
  Kind kind = Kind::Button;
  Shape shape = Shape::Rect;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // out of the panel; a knob's axis
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();       // in-plane axes: size.x along u, size.y along v
  Eigen::Vector3d v = Eigen::Vector3d::UnitY();
  Eigen::Vector2d size = Eigen::Vector2d::Zero();     // rect: width, height; circle: diameter
  // Knobs: the encoder mapping.
  int countsPerDetent = 1;
  double angleMinRad = 0, angleMaxRad = 0;
  bool endless = false;  // no angle_range_deg: the knob turns freely and its angle wraps at 2 pi

  // `p` in panel coordinates (along u, v from the centre); the border counts as inside.
  bool contains(const Eigen::Vector2d& p) const;
};

struct OutputPatch {
  std::string id;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // LEDs: diameter, diameter
};

struct Outputs {
  bool hasLcd = false;
  OutputPatch lcd;
  std::vector<std::string> lcdDigits, lcdIcons;  // state variable names, left to right
  std::string lcdColon;
  std::vector<OutputPatch> leds;
  std::string orientedKnob, knobState;  // knob_orientation: which knob shows which state variable
};

struct Prototype {
  std::string name;
  Eigen::Isometry3d T_board_prototype = Eigen::Isometry3d::Identity();
  // The rapid prototype's box below the panel (z from -size.z to 0); zero when the file has no `body`.
  Eigen::Vector3d bodySize = Eigen::Vector3d::Zero();
  Eigen::Vector3d bodyColorRgb = Eigen::Vector3d(225, 225, 228);  // 0..255
  std::vector<Control> controls;  // buttons first, then knobs, in file order
  Outputs outputs;
  // The `behavior:` section: which model runs the product; none without one.
  std::optional<behavior::BehaviorConfig> behavior;

  const Control* find(std::string_view id) const;
  const Control* firstKnob() const;
  // A prototype file's root (a run config's `prototype` section). Its `tags` are the
  // board's business (Board::addTags); they are checked there.
  static Result<Prototype> parse(const ParamNode& prototype);
};

}  // namespace imp::product
