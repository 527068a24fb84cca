#pragma once
// What the product's output elements show in one frame, read from the behaviour
// model's latest state through the prototype file's `outputs` (dissertation 4.3.2):
// which atlas cell each LCD patch shows, each LED's colour, the knob's angle.
#include <string>
#include <vector>

#include "runtime/behavior/behavior.hpp"
#include "runtime/core/product/prototype.hpp"

namespace imp::render {

struct OutputState {
  bool known = false;           // false until the model published a state
  std::vector<int> lcdCells;    // LCD patches, in LcdLayout order
  std::vector<bool> ledsLit;    // this frame: flashing LEDs alternate at 2 Hz
  double knobAngleRad = 0;      // the oriented knob's angle from the model (0 when none)
};

// The LCD's patches: digits with the colon in their middle on the top row, icons below.
struct LcdPatch {
  enum class Kind { Digit, Colon, Icon } kind = Kind::Digit;
  std::string state;   // its state variable
  int iconIndex = 0;   // icons: position in outputs.lcd.icons
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // in the LCD's rectangle, 0..1 (x right, y down)
};
std::vector<LcdPatch> lcdLayout(const product::Outputs& outputs);

class OutputMapper {
 public:
  // Resolves the output elements' state variables among the model's state names; a
  // variable the model does not publish shows as blank / off, and is listed in missing().
  OutputMapper(const product::Outputs& outputs, const std::vector<std::string>& stateNames);
  // `timeS` clocks the flashing LEDs.
  void map(const behavior::StateSnapshot& state, double timeS, OutputState& out) const;
  void blank(OutputState& out) const;
  const std::vector<std::string>& missing() const { return missing_; }

 private:
  int index(const std::string& name, const std::vector<std::string>& stateNames);
  std::vector<LcdPatch> patches_;
  std::vector<int> patchState_, ledState_;
  int knobState_ = -1;
  std::vector<std::string> missing_;
};

}  // namespace imp::render
