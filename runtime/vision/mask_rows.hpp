#pragma once
// Scans along one row of a Gray8 mask (255 = key), for the fingertip search. The
// search's cost is these scans. A libc memchr call per row costs more in call and
// set-up than the 200 bytes of a window row it looks at (the window paid 6.5 ns a
// row against 11.7 ns for a whole 800-pixel row), so short stretches are tested
// with one vector OR instead; long ones keep memchr, the fastest scan there is.
#include <bit>
#include <cstdint>
#include <cstring>

namespace imp::vision::rows {

inline std::uint64_t load8(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

constexpr int kMemchrFrom = 320;  // bytes; measured: the window's 200 are faster inline
constexpr std::uint64_t kOnes = 0x0101010101010101ull, kHighs = 0x8080808080808080ull;

// True when row[x, x1) holds any nonzero byte, for x1 - x >= 16: one OR over
// 16-byte vectors and a single test at the end, no branch per block.
inline bool anySet(const std::uint8_t* row, int x, int x1) {
  using V16 = std::uint8_t __attribute__((vector_size(16)));
  auto load = [row](int at) {
    V16 v;
    std::memcpy(&v, row + at, sizeof v);
    return v;
  };
  V16 a{}, b{};  // two chains: the ORs of one row need not wait on each other
  for (; x + 32 <= x1; x += 32) {
    a |= load(x);
    b |= load(x + 16);
  }
  if (x + 16 <= x1) a |= load(x);
  a |= b | load(x1 - 16);  // the tail, overlapping what was read
  std::uint64_t halves[2];
  std::memcpy(halves, &a, sizeof halves);
  return (halves[0] | halves[1]) != 0;
}

// The first x in [x, x1) with row[x] == 255, or x1.
inline int nextKey(const std::uint8_t* row, int x, int x1) {
  // Over a long stretch libc's vector memchr wins; its set-up loses on short ones.
  if (x1 - x >= kMemchrFrom) {
    const void* p = std::memchr(row + x, 0xFF, static_cast<std::size_t>(x1 - x));
    return p != nullptr ? static_cast<int>(static_cast<const std::uint8_t*>(p) - row) : x1;
  }
  // Most rows of a window are background (0): one test says so.
  if (x1 - x >= 16 && !anySet(row, x, x1)) return x1;
  for (; x + 8 <= x1; x += 8) {
    // 255 bytes are the zero bytes of ~w; the lowest flagged lane is exact.
    const std::uint64_t v = ~load8(row + x);
    const std::uint64_t zero = (v - kOnes) & ~v & kHighs;
    if (zero != 0) return x + std::countr_zero(zero) / 8;
  }
  for (; x < x1; ++x)
    if (row[x] == 255) return x;
  return x1;
}

// The first x in [x, x1) with row[x] != 255, or x1: the end of the run at x.
inline int runEnd(const std::uint8_t* row, int x, int x1) {
  for (; x + 8 <= x1; x += 8) {
    const std::uint64_t notKey = ~load8(row + x);
    if (notKey != 0) return x + std::countr_zero(notKey) / 8;
  }
  for (; x < x1; ++x)
    if (row[x] != 255) return x;
  return x1;
}

// The smallest s in [x0, x] with row[s..x] all 255, for row[x] == 255: the run's start.
inline int runStart(const std::uint8_t* row, int x0, int x) {
  for (; x - 8 >= x0; x -= 8) {  // bytes x-8 .. x-1
    const std::uint64_t notKey = ~load8(row + x - 8);
    if (notKey != 0) return x - std::countl_zero(notKey) / 8;
  }
  while (x > x0 && row[x - 1] == 255) --x;
  return x;
}

}  // namespace imp::vision::rows
