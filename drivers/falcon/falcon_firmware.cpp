#include "drivers/falcon/falcon_firmware.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <iterator>

#include "hal/clock.hpp"

namespace imp::drivers::falcon {
namespace {

constexpr int kHandshakeTries = 100;  // libnifalcon's count: the bootloader often misses the first ones
constexpr int kReadSliceMs = 100;     // one bulk read; the latency timer answers within 16 ms anyway

Status controls(FalconUsb& usb, std::initializer_list<std::pair<std::uint8_t, std::uint16_t>> requests) {
  for (auto [request, value] : requests)
    if (auto s = usb.control(request, value); !s) return withContext(s.error(), "Falcon firmware mode: ");
  return {};
}

// Payload bytes until `enough` says so or `timeoutMs` passed. Empty and status-only
// reads are the chip's normal answer while the bootloader is still sending, so they
// are read past, not taken as the end (libnifalcon's loadFirmware loops on them too).
template <class Enough>
Result<std::vector<std::uint8_t>> readUntil(FalconUsb& usb, int timeoutMs, Enough enough) {
  // A multiple of 64: a transfer that fills it ends on a packet boundary (no overflow).
  std::array<std::uint8_t, 8 * ftdi::kUsbPacket> buf{};
  std::vector<std::uint8_t> payload;
  const TimestampNs deadline = monotonicNowNs() + static_cast<TimestampNs>(timeoutMs) * 1'000'000;
  do {
    auto n = usb.read(buf, kReadSliceMs);
    if (!n) return std::unexpected(n.error());
    appendFt232Payload(std::span<const std::uint8_t>(buf.data(), *n), payload);
  } while (!enough(payload) && monotonicNowNs() < deadline);
  return payload;
}

// The bootloader answers 0a 43 0d with 0a 44 2c 0d; macOS hosts see a leading 00
// (libnifalcon's setFirmwareMode accepts both).
Status handshake(FalconUsb& usb, const UploadTiming& timing) {
  const std::uint8_t hello[] = {0x0a, 0x43, 0x0d};
  const std::vector<std::uint8_t> answer = {0x0a, 0x44, 0x2c, 0x0d};
  auto matches = [&](const std::vector<std::uint8_t>& got) {
    if (got == answer) return true;
    return got.size() == 5 && got[0] == 0 && std::equal(answer.begin(), answer.end(), got.begin() + 1);
  };
  for (int i = 0; i < kHandshakeTries; ++i) {
    if (auto s = usb.write(hello); !s) return s;
    auto got = readUntil(usb, timing.handshakeSliceMs, [&](const auto& g) { return matches(g) || g.size() >= 5; });
    if (!got) return std::unexpected(got.error());
    if (matches(*got)) return {};
  }
  return fail(ErrorCode::Io, "Falcon firmware mode: the bootloader did not answer the 0a 43 0d handshake in " +
                                 std::to_string(kHandshakeTries) + " tries");
}

Status sendChunkChecked(FalconUsb& usb, std::span<const std::uint8_t> chunk, std::size_t offset, const UploadTiming& timing) {
  if (auto s = usb.write(chunk); !s) return s;
  auto got = readUntil(usb, timing.echoTimeoutMs, [&](const auto& g) { return g.size() >= chunk.size(); });
  if (!got) return std::unexpected(got.error());
  const std::string at = " at byte " + std::to_string(offset);
  if (got->size() < chunk.size())
    return fail(ErrorCode::Timeout, "Falcon firmware upload: " + std::to_string(got->size()) + " of " +
                                        std::to_string(chunk.size()) + " echo bytes in " +
                                        std::to_string(timing.echoTimeoutMs) + " ms" + at);
  if (got->size() > chunk.size())
    return fail(ErrorCode::Io, "Falcon firmware upload: " + std::to_string(got->size()) + " echo bytes for " +
                                   std::to_string(chunk.size()) + " sent" + at);
  const auto diff = std::mismatch(chunk.begin(), chunk.end(), got->begin());
  if (diff.first != chunk.end())
    return fail(ErrorCode::Io, "Falcon firmware upload: echo differs at byte " +
                                   std::to_string(offset + static_cast<std::size_t>(diff.first - chunk.begin())));
  return {};
}

}  // namespace

void appendFt232Payload(std::span<const std::uint8_t> transfer, std::vector<std::uint8_t>& payload) {
  for (std::size_t at = 0; at < transfer.size(); at += ftdi::kUsbPacket) {
    const std::size_t end = std::min(transfer.size(), at + ftdi::kUsbPacket);
    if (end > at + ftdi::kStatusBytes) payload.insert(payload.end(), transfer.begin() + static_cast<std::ptrdiff_t>(at + ftdi::kStatusBytes),
                                                      transfer.begin() + static_cast<std::ptrdiff_t>(end));
  }
}

Status setStreamingMode(FalconUsb& usb) {
  return controls(usb, {{ftdi::kLatency, 1}, {ftdi::kBaud, ftdi::kBaudStreaming},
                        {ftdi::kReset, ftdi::kPurgeRx}, {ftdi::kReset, ftdi::kPurgeTx}});
}

Status uploadFirmware(FalconUsb& usb, std::span<const std::uint8_t> firmware, const UploadTiming& timing) {
  if (firmware.empty()) return fail(ErrorCode::InvalidArgument, "Falcon firmware upload: the firmware file is empty");
  // 9600 8N1, no flow control, RTS low, DTR pulsed: resets the microcontroller into its bootloader.
  if (auto s = controls(usb, {{ftdi::kReset, ftdi::kPurgeRx}, {ftdi::kReset, ftdi::kPurgeTx},
                              {ftdi::kLatency, 16}, {ftdi::kBaud, ftdi::kBaud9600}, {ftdi::kData, ftdi::kData8N1},
                              {ftdi::kFlowCtrl, 0}, {ftdi::kModemCtrl, ftdi::kRtsLow},
                              {ftdi::kModemCtrl, ftdi::kDtrLow}, {ftdi::kModemCtrl, ftdi::kDtrHigh}});
      !s)
    return s;
  if (auto s = handshake(usb, timing); !s) return s;
  if (auto s = controls(usb, {{ftdi::kModemCtrl, ftdi::kDtrLow}, {ftdi::kBaud, ftdi::kBaud140000}}); !s) return s;
  const std::uint8_t ready[] = {'A'};
  if (auto s = usb.write(ready); !s) return s;
  auto ack = readUntil(usb, timing.echoTimeoutMs, [](const auto& g) { return !g.empty(); });
  if (!ack) return std::unexpected(ack.error());
  if (ack->size() != 1 || (*ack)[0] != 'A')
    return fail(ErrorCode::Io, "Falcon firmware mode: the bootloader did not acknowledge 'A' (" +
                                   std::to_string(ack->size()) + " bytes back)");
  for (std::size_t off = 0; off < firmware.size(); off += kFirmwareChunk) {
    const std::size_t n = std::min(kFirmwareChunk, firmware.size() - off);
    if (auto s = sendChunkChecked(usb, firmware.subspan(off, n), off, timing); !s) return s;
  }
  return setStreamingMode(usb);
}

Result<std::vector<std::uint8_t>> readFirmwareFile(const std::string& path, const std::string& key) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::NotFound, key + ": cannot read the Falcon firmware file '" + path + "' (" + std::strerror(errno) + "); imp does not ship it: point " + key + " at your copy of Novint's firmware");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return fail(ErrorCode::Io, key + ": error reading '" + path + "'");
  if (bytes.empty()) return fail(ErrorCode::InvalidArgument, key + ": the firmware file '" + path + "' is empty");
  return bytes;
}

}  // namespace imp::drivers::falcon
