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
}  // namespace ftdi

// A full-speed bulk packet is 64 bytes and the FT232 prefixes 2 status bytes, so an
// echo of at most 62 bytes arrives in one read.
constexpr std::size_t kFirmwareChunk = 62;

// Streaming mode: latency 1 ms, the streaming baud divisor, both FIFOs purged.
Status setStreamingMode(FalconUsb& usb);
// The whole upload; on success the device is in streaming mode.
Status uploadFirmware(FalconUsb& usb, std::span<const std::uint8_t> firmware);
// Reads the file; errors name `key` and the path.
Result<std::vector<std::uint8_t>> readFirmwareFile(const std::string& path, const std::string& key);

}  // namespace imp::drivers::falcon
