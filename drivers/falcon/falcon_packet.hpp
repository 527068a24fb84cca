#pragma once
// The Novint firmware's 16-byte packets (libnifalcon's FalconFirmwareNovintSDK):
// '<', 3 motors x 4 nibbles (least significant first), an info byte, a spare byte,
// '>', with 0x41 added to bytes 1..14 so that every byte is printable. The host
// sends motor torques and the LED/homing byte; the firmware answers each packet
// with the encoders, the homing status (high nibble) and the grip buttons.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace imp::drivers::falcon {

constexpr std::size_t kPacketSize = 16;
using Packet = std::array<std::uint8_t, kPacketSize>;

enum Led : std::uint8_t { kLedGreen = 0x2, kLedBlue = 0x4, kLedRed = 0x8 };
constexpr std::uint8_t kHomingMode = 0x1;

struct Command {
  std::array<std::int16_t, 3> motor{};  // signed torque counts, |value| <= 4095
  std::uint8_t leds = 0;                // Led bits
  bool homing = false;
};

struct Reply {
  std::array<std::int16_t, 3> encoder{};
  std::uint8_t homed = 0;    // bit i: motor i has found its index mark
  std::uint8_t buttons = 0;  // the four-button grip, bit i = button i
};

Packet encodeCommand(const Command& c);
Packet encodeReply(const Reply& r);  // the firmware's side: for fakes and tests
std::optional<Reply> decodeReply(std::span<const std::uint8_t, kPacketSize> p);
std::optional<Command> decodeCommand(std::span<const std::uint8_t, kPacketSize> p);

// Reassembles replies from the byte stream (USB reads split and join packets at
// will); a malformed packet is dropped up to the next '<'.
class ReplyStream {
 public:
  // Feeds payload bytes (modem-status bytes already removed); returns the newest
  // complete reply, if any arrived.
  std::optional<Reply> feed(std::span<const std::uint8_t> bytes);
  std::size_t dropped() const { return dropped_; }

 private:
  Packet pending_{};
  std::size_t have_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace imp::drivers::falcon
