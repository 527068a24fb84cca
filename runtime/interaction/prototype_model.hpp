#pragma once
// The product's interface as the prototype file declares it, in the prototype frame
// (metres): the controls the fingertip ray can enable (buttons, knobs with their
// encoder mapping) and the output elements the compositor draws (LCD, LEDs, knob
// orientation). The sim has its own reader of the same file; the runtime must not
// depend on sim_devices/, hence this one.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"

namespace imp::interaction {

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

struct PrototypeModel {
  std::string name;
  Eigen::Isometry3d T_board_prototype = Eigen::Isometry3d::Identity();
  // The rapid prototype's box below the panel (z from -size.z to 0); zero when the file has no `body`.
  Eigen::Vector3d bodySize = Eigen::Vector3d::Zero();
  Eigen::Vector3d bodyColorRgb = Eigen::Vector3d(225, 225, 228);  // 0..255
  std::vector<Control> controls;  // buttons first, then knobs, in file order
  Outputs outputs;

  const Control* find(std::string_view id) const;
  const Control* firstKnob() const;
  // Reads a run config's `prototype` section (or a prototype file's root).
  static Result<PrototypeModel> parse(const ParamNode& prototype);
};

}  // namespace imp::interaction
