#pragma once
// The Falcon's FT232 with Novint's bootloader and firmware behind it, as far as the
// driver sees, with the chip's USB framing rather than one payload per read:
// - every 64-byte bulk-in packet starts with 2 modem-status bytes, so it carries at
//   most 62 payload bytes, and with nothing to send the chip still answers with a
//   2-byte status-only packet (FTDI AN232B-04 "Data Transfer Comparison"; pyftdi's
//   Ftdi.read_data_bytes strips the status per packet and reads past status-only ones);
// - a bulk transfer gathers packets until a short one (< 64 bytes) or the host's
//   buffer is full, and a packet larger than the room left is an overflow (libusb's
//   LIBUSB_ERROR_OVERFLOW), so transfers hold several packets back to back;
// - where the chip cuts its FIFO into packets depends on its timing: while the
//   bootloader echoes, the fake cuts at random points (seeded) and puts status-only
//   packets in between. The bootloader protocol (handshake 0a 43 0d -> 0a 44 2c 0d
//   at 9600 baud, 'A' -> 'A' at 140000, then every byte echoed) is libnifalcon's
//   FalconCommLibUSB::setFirmwareMode and FalconFirmware::loadFirmware.
#include <algorithm>
#include <deque>
#include <random>
#include <vector>

#include "drivers/falcon/falcon_firmware.hpp"
#include "drivers/falcon/falcon_packet.hpp"
#include "drivers/falcon/falcon_usb.hpp"

namespace imp::fakes {

using Bytes = std::vector<std::uint8_t>;

struct FakeFt232 : drivers::falcon::FalconUsb {
  std::vector<std::pair<std::uint8_t, std::uint16_t>> controls;
  std::deque<std::uint8_t> fifo;  // what the chip has to send, payload only
  Bytes uploaded;
  std::vector<drivers::falcon::Command> commands;
  std::vector<drivers::falcon::Command>* commandLog = nullptr;  // also appended to, if set (outlives the device)
  drivers::falcon::Reply state;
  bool firmwareLoaded = false, uploading = false, unplugged = false;
  int corruptEchoAt = -1;  // index into the upload whose echo is flipped (-1: none)
  int reads = 0, statusOnlyPackets = 0, multiPacketTransfers = 0;
  std::uint16_t baud = 0;
  std::mt19937 rng{31};

  Status control(std::uint8_t request, std::uint16_t value) override {
    using namespace drivers::falcon;
    if (unplugged) return fail(ErrorCode::Disconnected, "fake: gone");
    controls.emplace_back(request, value);
    if (request == ftdi::kReset && value == ftdi::kPurgeRx) fifo.clear();
    if (request == ftdi::kBaud) baud = value;
    if (request == ftdi::kBaud && value == ftdi::kBaudStreaming && uploading) uploading = false, firmwareLoaded = !uploaded.empty();
    return {};
  }

  Status write(std::span<const std::uint8_t> b) override {
    using namespace drivers::falcon;
    if (unplugged) return fail(ErrorCode::Disconnected, "fake: gone");
    const Bytes bytes(b.begin(), b.end());
    if (uploading) {
      for (std::uint8_t x : bytes) {
        const bool flip = static_cast<int>(uploaded.size()) == corruptEchoAt;
        uploaded.push_back(x);
        fifo.push_back(flip ? static_cast<std::uint8_t>(x ^ 0xff) : x);
      }
    } else if (bytes == Bytes{0x0a, 0x43, 0x0d} && baud == ftdi::kBaud9600) {
      send({0x0a, 0x44, 0x2c, 0x0d});
    } else if (bytes == Bytes{'A'} && baud == ftdi::kBaud140000) {
      send({'A'});
      uploading = true;
    } else if (bytes.size() == kPacketSize && firmwareLoaded) {
      commands.push_back(*decodeCommand(std::span<const std::uint8_t, kPacketSize>(bytes.data(), kPacketSize)));
      if (commandLog != nullptr) commandLog->push_back(commands.back());
      const Packet p = encodeReply(state);
      send(Bytes(p.begin(), p.end()));
    }
    return {};
  }
  void send(const Bytes& payload) { fifo.insert(fifo.end(), payload.begin(), payload.end()); }

  // Payload bytes for the next packet: 0 for a status-only one.
  std::size_t nextPacketPayload() {
    using drivers::falcon::ftdi::kPacketPayload;
    const std::size_t most = std::min(kPacketPayload, fifo.size());
    if (most == 0 || firmwareLoaded) return most;  // streaming: one reply per packet, as the tests expect
    std::uniform_int_distribution<int> pick(0, 3);
    const int kind = pick(rng);
    if (kind == 0) return 0;     // the latency timer fired before the bootloader's bytes came
    if (kind == 1) return most;  // full packet: the transfer goes on to the next
    return std::uniform_int_distribution<std::size_t>(1, most)(rng);
  }

  Result<std::size_t> read(std::span<std::uint8_t> into, int) override {
    using namespace drivers::falcon;
    if (unplugged) return fail(ErrorCode::Disconnected, "LIBUSB_ERROR_NO_DEVICE");
    ++reads;
    std::size_t used = 0, packets = 0;
    while (used < into.size()) {
      const std::size_t n = nextPacketPayload();
      if (into.size() - used < ftdi::kStatusBytes + n) return fail(ErrorCode::Io, "fake: LIBUSB_ERROR_OVERFLOW");
      into[used] = 0x31, into[used + 1] = 0x60;  // modem status: CTS, DSR; THRE, TEMT
      std::copy_n(fifo.begin(), n, into.begin() + static_cast<std::ptrdiff_t>(used + ftdi::kStatusBytes));
      fifo.erase(fifo.begin(), fifo.begin() + static_cast<std::ptrdiff_t>(n));
      used += ftdi::kStatusBytes + n;
      ++packets;
      if (n == 0) ++statusOnlyPackets;
      if (ftdi::kStatusBytes + n < ftdi::kUsbPacket) break;  // a short packet ends the transfer
    }
    if (packets > 1) ++multiPacketTransfers;
    return used;
  }
  std::string describe() const override { return "fake Falcon"; }
};

}  // namespace imp::fakes
