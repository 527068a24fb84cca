#include "drivers/falcon/falcon_packet.hpp"

namespace imp::drivers::falcon {
namespace {

constexpr std::uint8_t kOffset = 0x41;

Packet frame(const std::array<std::int16_t, 3>& words, std::uint8_t info) {
  Packet p{};
  p[0] = '<';
  for (int m = 0; m < 3; ++m) {
    const auto v = static_cast<std::uint16_t>(words[static_cast<std::size_t>(m)]);
    for (int n = 0; n < 4; ++n) p[static_cast<std::size_t>(1 + 4 * m + n)] = (v >> (4 * n)) & 0xf;
  }
  p[13] = info;
  p[14] = 0;
  for (std::size_t i = 1; i < 15; ++i) p[i] = static_cast<std::uint8_t>(p[i] + kOffset);
  p[15] = '>';
  return p;
}

// The three words and the info byte, or nothing if a nibble byte is out of range.
std::optional<std::array<std::int16_t, 3>> words(std::span<const std::uint8_t, kPacketSize> p) {
  if (p[0] != '<' || p[15] != '>') return std::nullopt;
  std::array<std::int16_t, 3> w{};
  for (int m = 0; m < 3; ++m) {
    std::uint16_t v = 0;
    for (int n = 0; n < 4; ++n) {
      const std::uint8_t b = p[static_cast<std::size_t>(1 + 4 * m + n)];
      if (b < kOffset || b > kOffset + 0xf) return std::nullopt;
      v = static_cast<std::uint16_t>(v | ((b - kOffset) << (4 * n)));
    }
    w[static_cast<std::size_t>(m)] = static_cast<std::int16_t>(v);
  }
  if (p[13] < kOffset) return std::nullopt;
  return w;
}

}  // namespace

Packet encodeCommand(const Command& c) {
  return frame(c.motor, static_cast<std::uint8_t>(c.leds | (c.homing ? kHomingMode : 0)));
}

Packet encodeReply(const Reply& r) {
  return frame(r.encoder, static_cast<std::uint8_t>(((r.homed & 0x7) << 4) | (r.buttons & 0xf)));
}

std::optional<Reply> decodeReply(std::span<const std::uint8_t, kPacketSize> p) {
  auto w = words(p);
  if (!w) return std::nullopt;
  const std::uint8_t info = static_cast<std::uint8_t>(p[13] - kOffset);
  return Reply{*w, static_cast<std::uint8_t>((info >> 4) & 0x7), static_cast<std::uint8_t>(info & 0xf)};
}

std::optional<Command> decodeCommand(std::span<const std::uint8_t, kPacketSize> p) {
  auto w = words(p);
  if (!w) return std::nullopt;
  const std::uint8_t info = static_cast<std::uint8_t>(p[13] - kOffset);
  return Command{*w, static_cast<std::uint8_t>(info & 0xe), (info & kHomingMode) != 0};
}

std::optional<Reply> ReplyStream::feed(std::span<const std::uint8_t> bytes) {
  std::optional<Reply> newest;
  for (std::uint8_t b : bytes) {
    if (have_ == 0 && b != '<') continue;  // resynchronise on the next start byte
    pending_[have_++] = b;
    if (have_ < kPacketSize) {
      if (b == '>') ++dropped_, have_ = 0;  // ended early
      continue;
    }
    have_ = 0;
    if (auto r = decodeReply(pending_)) newest = r;
    else ++dropped_;
  }
  return newest;
}

}  // namespace imp::drivers::falcon
