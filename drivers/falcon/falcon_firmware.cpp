#include "drivers/falcon/falcon_firmware.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <iterator>

namespace imp::drivers::falcon {
namespace {

constexpr int kTimeoutMs = 1000;
constexpr int kHandshakeTries = 100;  // the bootloader often misses the first ones

Status controls(FalconUsb& usb, std::initializer_list<std::pair<std::uint8_t, std::uint16_t>> requests) {
  for (auto [request, value] : requests)
    if (auto s = usb.control(request, value); !s) return withContext(s.error(), "Falcon firmware mode: ");
  return {};
}

// Bytes of one read with the modem-status pair removed.
Result<std::vector<std::uint8_t>> readPayload(FalconUsb& usb) {
  std::array<std::uint8_t, 512> buf{};
  auto n = usb.read(buf, kTimeoutMs);
  if (!n) return std::unexpected(n.error());
  if (*n < 2) return std::vector<std::uint8_t>{};
  return std::vector<std::uint8_t>(buf.begin() + 2, buf.begin() + static_cast<std::ptrdiff_t>(*n));
}

// The bootloader answers 0a 43 0d with 0a 44 2c 0d (some hosts see a leading 00).
Status handshake(FalconUsb& usb) {
  const std::uint8_t hello[] = {0x0a, 0x43, 0x0d};
  const std::vector<std::uint8_t> answer = {0x0a, 0x44, 0x2c, 0x0d};
  for (int i = 0; i < kHandshakeTries; ++i) {
    if (auto s = usb.write(hello); !s) return s;
    auto got = readPayload(usb);
    if (!got) return std::unexpected(got.error());
    if (*got == answer) return {};
    if (got->size() == 5 && (*got)[0] == 0 && std::equal(answer.begin(), answer.end(), got->begin() + 1)) return {};
  }
  return fail(ErrorCode::Io, "Falcon firmware mode: the bootloader did not answer the 0a 43 0d handshake");
}

Status sendChunkChecked(FalconUsb& usb, std::span<const std::uint8_t> chunk, std::size_t offset) {
  if (auto s = usb.write(chunk); !s) return s;
  std::size_t echoed = 0;
  while (echoed < chunk.size()) {
    auto got = readPayload(usb);
    if (!got) return std::unexpected(got.error());
    if (got->empty()) return fail(ErrorCode::Timeout, "Falcon firmware upload: no echo at byte " + std::to_string(offset + echoed));
    if (echoed + got->size() > chunk.size() || !std::equal(got->begin(), got->end(), chunk.begin() + static_cast<std::ptrdiff_t>(echoed)))
      return fail(ErrorCode::Io, "Falcon firmware upload: echo differs at byte " + std::to_string(offset + echoed));
    echoed += got->size();
  }
  return {};
}

}  // namespace

Status setStreamingMode(FalconUsb& usb) {
  return controls(usb, {{ftdi::kLatency, 1}, {ftdi::kBaud, ftdi::kBaudStreaming},
                        {ftdi::kReset, ftdi::kPurgeRx}, {ftdi::kReset, ftdi::kPurgeTx}});
}

Status uploadFirmware(FalconUsb& usb, std::span<const std::uint8_t> firmware) {
  if (firmware.empty()) return fail(ErrorCode::InvalidArgument, "Falcon firmware upload: the firmware file is empty");
  // 9600 8N1, no flow control, RTS low, DTR pulsed: resets the microcontroller into its bootloader.
  if (auto s = controls(usb, {{ftdi::kReset, ftdi::kPurgeRx}, {ftdi::kReset, ftdi::kPurgeTx},
                              {ftdi::kLatency, 16}, {ftdi::kBaud, ftdi::kBaud9600}, {ftdi::kData, ftdi::kData8N1},
                              {ftdi::kFlowCtrl, 0}, {ftdi::kModemCtrl, ftdi::kRtsLow},
                              {ftdi::kModemCtrl, ftdi::kDtrLow}, {ftdi::kModemCtrl, ftdi::kDtrHigh}});
      !s)
    return s;
  if (auto s = handshake(usb); !s) return s;
  if (auto s = controls(usb, {{ftdi::kModemCtrl, ftdi::kDtrLow}, {ftdi::kBaud, ftdi::kBaud140000}}); !s) return s;
  const std::uint8_t ready[] = {'A'};
  if (auto s = usb.write(ready); !s) return s;
  auto ack = readPayload(usb);
  if (!ack) return std::unexpected(ack.error());
  if (ack->size() != 1 || (*ack)[0] != 'A')
    return fail(ErrorCode::Io, "Falcon firmware mode: the bootloader did not acknowledge 'A'");
  for (std::size_t off = 0; off < firmware.size(); off += kFirmwareChunk) {
    const std::size_t n = std::min(kFirmwareChunk, firmware.size() - off);
    if (auto s = sendChunkChecked(usb, firmware.subspan(off, n), off); !s) return s;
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
