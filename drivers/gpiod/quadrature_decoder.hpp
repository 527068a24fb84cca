#pragma once
// Quadrature decoding with a state table: each valid Gray-code step of the (A, B)
// pair is +1 or -1; a step that flips both lines at once is invalid - counted, and
// not turned into a jump. `transitionsPerCount` steps make one reported count
// (4 for an encoder that clicks once per full quadrature cycle).
#include <cstdint>

namespace imp::drivers {

class QuadratureDecoder {
 public:
  explicit QuadratureDecoder(int transitionsPerCount = 4, int initialState = 0)
      : perCount_(transitionsPerCount > 0 ? transitionsPerCount : 1), state_(initialState & 3) {}

  // Feeds the new (A << 1 | B) state; returns the reported counts it completes (-1, 0, +1).
  int update(int state) {
    // Row: old state, column: new state; +1 clockwise (00->01->11->10), -1 back, 0 none,
    // 2 invalid (both lines changed).
    static constexpr int kTable[4][4] = {{0, 1, -1, 2}, {-1, 0, 2, 1}, {1, 2, 0, -1}, {2, -1, 1, 0}};
    state &= 3;
    const int step = kTable[state_][state];
    state_ = state;
    if (step == 2) {
      ++invalid_;
      return 0;
    }
    sub_ += step;
    if (sub_ >= perCount_) return sub_ -= perCount_, 1;
    if (sub_ <= -perCount_) return sub_ += perCount_, -1;
    return 0;
  }

  std::uint64_t invalidTransitions() const { return invalid_; }

 private:
  int perCount_;
  int state_;
  int sub_ = 0;
  std::uint64_t invalid_ = 0;
};

}  // namespace imp::drivers
