#pragma once
// Putting the FT232 into firmware-loading mode, uploading the user's firmware file
// and returning to streaming mode: the control-request sequence libnifalcon's
// FalconCommLibUSB sends, over the FalconUsb seam. The firmware is Novint's and
// never shipped with imp; the path comes from config (key `firmware`).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "drivers/falcon/falcon_usb.hpp"

namespace imp::drivers::falcon {

// FTDI SIO vendor requests and the values the Falcon needs.
namespace ftdi {
constexpr std::uint8_t kReset = 0, kModemCtrl = 1, kFlowCtrl = 2, kBaud = 3, kData = 4, kLatency = 9;
constexpr std::uint16_t kPurgeRx = 1, kPurgeTx = 2;
constexpr std::uint16_t kBaud9600 = 0x4138, kBaud140000 = 0x15, kBaudStreaming = 0x2;
constexpr std::uint16_t kData8N1 = 8;
constexpr std::uint16_t kRtsLow = 0x0200, kDtrLow = 0x0100, kDtrHigh = 0x0101;
// A full-speed bulk packet is 64 bytes and the FT232 starts each with 2 modem-status
// bytes, so a packet carries at most 62 payload bytes; with nothing to send it still
// sends the 2 status bytes alone (every latency-timer period).
constexpr std::size_t kUsbPacket = 64, kStatusBytes = 2, kPacketPayload = kUsbPacket - kStatusBytes;
}  // namespace ftdi

// The firmware goes out in chunks of at most one packet's payload, each echoed by
// the bootloader before the next (libnifalcon's FalconFirmware::loadFirmware).
constexpr std::size_t kFirmwareChunk = ftdi::kPacketPayload;

// Appends the payload of one bulk-in transfer: the 2 status bytes are dropped at the
// start of every 64-byte packet in it (a transfer only ends on a short packet, so the
// packets lie at multiples of 64), a status-only packet adds nothing.
void appendFt232Payload(std::span<const std::uint8_t> transfer, std::vector<std::uint8_t>& payload);

struct UploadTiming {
  int echoTimeoutMs = 1000;      // per chunk, reads of status-only packets included
  int handshakeSliceMs = 50;     // per handshake try (the bootloader misses many)
};

// Streaming mode: latency 1 ms, the streaming baud divisor, both FIFOs purged.
Status setStreamingMode(FalconUsb& usb);
// One whole upload; on success the device is in streaming mode. Retries (with the
// device opened again) are the caller's: FalconDevice::connect.
Status uploadFirmware(FalconUsb& usb, std::span<const std::uint8_t> firmware, const UploadTiming& timing = {});
// Reads the file; errors name `key` and the path.
Result<std::vector<std::uint8_t>> readFirmwareFile(const std::string& path, const std::string& key);

}  // namespace imp::drivers::falcon
