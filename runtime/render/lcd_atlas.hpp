#pragma once
// The textures of the product's display (dissertation Fig. 4.13): the LCD is a row of
// patches, each showing one cell of this atlas - a seven-segment digit, the colon, a
// function icon, or nothing - switched at run time by the model's state. Drawn once
// on the CPU (coverage 0..255) and uploaded as one texture; tests match rendered
// patches against the same cells.
#include <cstdint>
#include <vector>

namespace imp::render {

class LcdAtlas {
 public:
  static constexpr int kCellWidth = 24;
  static constexpr int kCellHeight = 40;
  enum Cell : int {
    kDigit0 = 0,  // digits 0..9 are cells 0..9
    kBlank = 10,
    kColon = 11,
    kIconTimer = 12,
    kIconWeigh = 13,
    kIconKnead = 14,
    kIconReverse = 15,
    kCellCount = 16
  };

  LcdAtlas();
  int width() const { return kCellWidth * kCellCount; }
  int height() const { return kCellHeight; }
  // Row-major, one byte per pixel: 255 = ink.
  const std::vector<std::uint8_t>& coverage() const { return coverage_; }
  std::uint8_t at(int cell, int x, int y) const {
    return coverage_[static_cast<std::size_t>(y) * width() + cell * kCellWidth + x];
  }

  // Cell for an LCD digit value: 0..9, anything else (the model's -1) is blank.
  static int digitCell(double value);
  // Icon `index` (0: timer, 1: weigh, 2: knead, 3: reverse, then cycling) when on, else blank.
  static int iconCell(int index, bool on);

 private:
  std::vector<std::uint8_t> coverage_;
};

}  // namespace imp::render
