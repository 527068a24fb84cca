// The raw TCP link's state frames (Simulink TCP/IP blocks): bytes from the peer cut into
// frames, decoded, checked for plausibility, the seq element taken - what TcpBehavior does
// with each frame. The first two bytes choose the format, so one corpus covers all of them.
#include <cstring>
#include <vector>

#include "runtime/behavior/raw_codec.hpp"
#include "runtime/behavior/state_plausibility.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using namespace imp::behavior;

// byte 0: element type (bits 0-1), byte order (bit 2), declared value type (bits 3-4), a
// declared range [0, 100] (bit 5); byte 1: elements per frame, 1 to 16.
struct Layout {
  RawFormat format;
  std::vector<StateBinding> states;
};

Layout layoutOf(std::uint8_t a, std::uint8_t b) {
  Layout l;
  l.format.type = static_cast<ElementType>(a & 3);
  l.format.order = (a & 4) != 0 ? ByteOrder::Big : ByteOrder::Little;
  l.states.resize(1 + (b & 15));
  for (std::size_t k = 0; k < l.states.size(); ++k) {
    StateBinding& s = l.states[k];
    s.state = "s" + std::to_string(k);
    s.value.type = static_cast<ValueType>((a >> 3) & 3);
    if ((a & 32) != 0) s.value.min = 0, s.value.max = 100;
  }
  return l;
}

}  // namespace

IMP_FUZZ_ENTRY {
  if (size < 2) return 0;
  const Layout l = layoutOf(data[0], data[1]);
  std::vector<double> values(l.states.size());
  const std::size_t frameBytes = l.format.frameBytes(values.size());
  std::vector<std::uint8_t> again(frameBytes);
  for (std::size_t at = 2; size - at >= frameBytes; at += frameBytes) {
    if (!decodeFrame(l.format, data + at, values)) continue;
    (void)implausibleState(values, l.states, l.format.type);
    (void)echoedSequence(values.back());
    // Every finite element of these types is exact in a double: encoding gives the bytes back.
    encodeFrame(l.format, values, again.data());
    if (std::memcmp(again.data(), data + at, frameBytes) != 0) std::abort();
  }
  return 0;
}
