#pragma once
// The two frames of the TCP link as the person wiring a Simulink model needs them:
// per element its 1-based number (as MATLAB counts), the name, the model variable,
// what it may be (type, range, unit) and its bytes in the frame. `imp behavior layout`
// prints it; the link quotes it when a frame looks wrong.
#include <string>
#include <vector>

#include "runtime/core/behavior_config.hpp"

namespace imp::behavior {

struct LayoutRow {
  int element = 0;  // from 1
  std::string name, variable, meaning;  // meaning: "press counter (cumulative)", "set", ...
  ValueDeclaration value;
  std::size_t firstByte = 0, bytes = 0;  // from 0, as a byte offset
};

struct FrameLayout {
  std::vector<LayoutRow> rows;
  std::size_t frameBytes = 0;
};

struct WireLayout {
  FrameLayout events, states;  // runtime -> model, model -> runtime
  std::string format;          // "raw: double, big-endian" or "jsonl"
};

WireLayout wireLayout(const BehaviorConfig& config);
// Both tables, aligned, with the frame sizes.
std::string layoutTable(const WireLayout& layout);
// One line: "23 elements of double, big-endian, 184 bytes per frame".
std::string frameSummary(const BehaviorConfig& config, const FrameLayout& frame);
// "[-1, 9]", "[0, 1]", "-" when nothing is declared.
std::string rangeText(const ValueDeclaration& value);

}  // namespace imp::behavior
