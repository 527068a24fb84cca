#include "runtime/render/output_state.hpp"

#include <cmath>

#include "runtime/render/lcd_atlas.hpp"

namespace imp::render {

std::vector<LcdPatch> lcdLayout(const product::Outputs& outputs) {
  std::vector<LcdPatch> patches;
  if (!outputs.hasLcd) return patches;
  // Top row: digits (1 unit wide each) with the colon (half a unit) after the first half.
  const std::size_t digits = outputs.lcdDigits.size();
  const bool colon = !outputs.lcdColon.empty();
  const double units = static_cast<double>(digits) + (colon ? 0.5 : 0.0);
  const double topBottom = outputs.lcdIcons.empty() ? 0.92 : 0.66;
  double x = 0.04;
  const double unit = 0.92 / std::max(units, 1.0);
  for (std::size_t i = 0; i < digits; ++i) {
    if (colon && i == digits / 2) {
      patches.push_back({LcdPatch::Kind::Colon, outputs.lcdColon, 0, x, 0.06, x + unit / 2, topBottom});
      x += unit / 2;
    }
    patches.push_back({LcdPatch::Kind::Digit, outputs.lcdDigits[i], 0, x, 0.06, x + unit, topBottom});
    x += unit;
  }
  // Bottom row: icons, square-ish, spread over the width.
  const std::size_t icons = outputs.lcdIcons.size();
  for (std::size_t i = 0; i < icons; ++i) {
    const double w = 0.92 / static_cast<double>(icons);
    patches.push_back({LcdPatch::Kind::Icon, outputs.lcdIcons[i], static_cast<int>(i), 0.04 + w * i + w * 0.3,
                       0.68, 0.04 + w * i + w * 0.7, 0.97});
  }
  return patches;
}

int OutputMapper::index(const std::string& name, const std::vector<std::string>& stateNames) {
  for (std::size_t i = 0; i < stateNames.size(); ++i)
    if (stateNames[i] == name) return static_cast<int>(i);
  missing_.push_back(name);
  return -1;
}

OutputMapper::OutputMapper(const product::Outputs& outputs, const std::vector<std::string>& stateNames)
    : patches_(lcdLayout(outputs)) {
  for (const LcdPatch& p : patches_) patchState_.push_back(index(p.state, stateNames));
  for (const product::OutputPatch& led : outputs.leds) ledState_.push_back(index(led.id, stateNames));
  if (!outputs.knobState.empty()) knobState_ = index(outputs.knobState, stateNames);
}

void OutputMapper::blank(OutputState& out) const {
  out.known = false;
  out.lcdCells.assign(patches_.size(), LcdAtlas::kBlank);
  out.ledsLit.assign(ledState_.size(), false);
  out.knobAngleRad = 0;
}

void OutputMapper::map(const behavior::StateSnapshot& state, double timeS, OutputState& out) const {
  blank(out);
  if (state.step == 0 && state.values.empty()) return;
  out.known = true;
  auto value = [&](int i) { return i >= 0 && static_cast<std::size_t>(i) < state.values.size() ? state.values[i] : NAN; };
  for (std::size_t p = 0; p < patches_.size(); ++p) {
    const double v = value(patchState_[p]);
    switch (patches_[p].kind) {
      case LcdPatch::Kind::Digit: out.lcdCells[p] = LcdAtlas::digitCell(v); break;
      case LcdPatch::Kind::Colon: out.lcdCells[p] = v > 0.5 ? LcdAtlas::kColon : LcdAtlas::kBlank; break;
      case LcdPatch::Kind::Icon: out.lcdCells[p] = LcdAtlas::iconCell(patches_[p].iconIndex, v > 0.5); break;
    }
  }
  // LEDs: 0 off, 1 on, 2 flashing (on for the first half of every 0.5 s).
  const bool flashPhase = std::fmod(std::max(timeS, 0.0), 0.5) < 0.25;
  for (std::size_t l = 0; l < ledState_.size(); ++l) {
    const long mode = std::isfinite(value(ledState_[l])) ? std::lround(value(ledState_[l])) : 0;
    out.ledsLit[l] = mode == 1 || (mode == 2 && flashPhase);
  }
  if (knobState_ >= 0 && std::isfinite(value(knobState_))) out.knobAngleRad = value(knobState_) * M_PI / 180.0;
}

}  // namespace imp::render
