#pragma once
// Quadrature decoding with a state table: each valid Gray-code step of the (A, B)
// pair is +1 or -1; a step that flips both lines at once is invalid - counted, and
// not turned into a jump. `transitionsPerCount` steps make one reported count
// (4 for an encoder that clicks once per full quadrature cycle).
#include <cstdint>

#include "drivers/gpiod/gpio_lines.hpp"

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

  int state() const { return state_; }
  std::uint64_t invalidTransitions() const { return invalid_; }

 private:
  int perCount_;
  int state_;
  int sub_ = 0;
  std::uint64_t invalid_ = 0;
};

// The decoder fed with the edges of lines A (0) and B (1), in time order (see
// GpioEdgeMerger). The v1 line-event ABI reports no sequence numbers (a full FIFO drops
// the new event with only a pr_debug), so a lost edge is seen only as an impossible
// transition: an edge that leaves its line at the level it had. With both edges
// requested the kernel reports the level it reads in the IRQ thread (gpiolib-cdev.c
// lineevent_irq_thread, gpiod_get_value_cansleep), so an edge dropped from a full FIFO,
// or two edges closer together than the IRQ thread's latency, repeat a level. (Each
// edge flips one line, so the decoder's both-lines step cannot occur here.)
class QuadratureEdges {
 public:
  QuadratureEdges(int transitionsPerCount, int initialState)
      : decoder_(transitionsPerCount, initialState), state_(initialState & 3) {}

  // The counts this edge completes (-1, 0, +1).
  int onEdge(const GpioEdge& e) {
    const int bit = e.line == 0 ? 2 : 1;  // A is the high bit
    if (((state_ & bit) != 0) == e.high) {
      ++repeatedLevels_;
      return 0;
    }
    state_ ^= bit;
    return decoder_.update(state_);
  }

  // Edges known to be lost (at least one per repeated level).
  std::uint64_t lostEdges() const { return repeatedLevels_; }

 private:
  QuadratureDecoder decoder_;
  int state_;
  std::uint64_t repeatedLevels_ = 0;
};

}  // namespace imp::drivers
